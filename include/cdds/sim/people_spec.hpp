// The people of a world file: single people on routes (`people:`) and crowds spawned between two
// regions (`flows:`), with the parameters of the walking model (`social_force:`). Parsed once with
// the world (worlds/README.md, "People"); every random quantity is drawn per run by the
// simulator's crowd (cdds/sim/crowd.hpp) from the run's seed. Metres, seconds, radians.
#pragma once

#include <string>
#include <vector>

#include "cdds/sim/geometry.hpp"

namespace cdds::sim {

// How a person reacts to the chair.
enum class Reaction {
  kYield,   // sees the chair and steers around it (a social and an obstacle force from it)
  kIgnore,  // the chair is invisible to them: only the chair can avoid a contact
};

// What the LiDAR sees of a person.
enum class BodyModel {
  kDisc,  // one disc of the person's radius
  kLegs,  // two leg discs that swing with the gait (what a LiDAR at a chair's mount height sees)
};

// What a person does at the end of the route.
enum class RouteMode {
  kOnce,  // stops at the last waypoint and stands there
  kLoop,  // walks on to the first waypoint again
  kBack,  // turns back along the route, and so on
};

// A value drawn uniformly in [lo, hi] per run (lo == hi: fixed), or from the walking speed's
// default normal distribution.
struct Draw {
  double lo = 0;
  double hi = 0;
  bool normal = false;  // N(mean, sd) clipped to [lo, hi] instead of uniform
  double mean = 0;
  double sd = 0;
};

// The preferred walking speed when a file gives none: N(1.34, 0.26) m/s clipped to [0.3, 2.0]
// (Weidmann's mean walking speed; pedsim draws the same).
inline Draw default_walking_speed() { return {0.3, 2.0, true, 1.34, 0.26}; }
// A person's radius when a file gives none: uniform in [0.2, 0.3] m.
inline Draw default_person_radius() { return {0.2, 0.3, false, 0, 0}; }

struct Waypoint {
  Vec2 at;             // m
  double pause = 0;    // s, standing still on arrival before walking on; default 0
};

// One person on a route. Before their start time they stand at the route's first point.
struct PersonSpec {
  std::string name;                   // for reports; default "person<i>"
  std::vector<Waypoint> route;        // route[0] is where they stand at the start (>= 1 point)
  RouteMode mode = RouteMode::kOnce;  // at the route's end; default once
  Draw speed = default_walking_speed();  // m/s, preferred speed
  Draw radius = default_person_radius();  // m, body radius
  double start_time = 0;              // s, when they start walking; default 0
  double start_jitter = 0;            // s, start drawn uniformly in [start_time, + jitter]; 0
  double route_jitter = 0;            // m, each waypoint moved uniformly within this radius; 0
  Reaction reacts = Reaction::kYield;  // default yield
  BodyModel body = BodyModel::kDisc;   // default disc
  std::string origin;                 // "file:line: people.<i>", for errors found at reset
};

// People spawned at `rate` (a Poisson process) in one region, walking to a point of the other,
// leaving the world when they arrive; never more than `max` at once.
struct FlowSpec {
  std::string name;           // default "flow<i>"
  Vec2 from_lo, from_hi;      // m, region people are spawned in
  Vec2 to_lo, to_hi;          // m, region they walk to
  bool both_ways = true;      // also spawn in `to`, walking to `from`; default true
  double rate = 0.5;          // people per s; default 0.5
  int max = 10;               // at most this many of the flow at once; default 10
  int initial = 0;            // people already under way at t = 0 (placed along their path); 0
  double start_time = 0;      // s, spawning starts; default 0
  Draw speed = default_walking_speed();  // m/s
  Draw radius = default_person_radius();  // m
  Reaction reacts = Reaction::kYield;
  BodyModel body = BodyModel::kDisc;
};

// The social force model (Helbing and Molnar 1995, with the person-person interaction of
// Moussaid et al. 2009), pedsim's parameters for the desired and social forces and Helbing,
// Farkas and Vicsek's (2000) for walls (docs/environment.md, "People").
struct SocialForceSpec {
  double relaxation_time = 0.5;   // s, tau: how fast a person takes up the desired velocity
  double factor_desired = 1.0;    // weight of the desired force
  double factor_social = 2.1;     // weight of the person-person (and person-chair) force
  double factor_obstacle = 25.0;  // m/s^2, weight of the obstacle force (A / m)
  double sigma_obstacle = 0.08;   // m, range of the obstacle force (exp(-gap / sigma))
  double obstacle_range = 0.6;    // m, walls and boxes farther than this exert nothing (beyond
                                  // 0.6 m the force is below 0.015 m/s^2)
  double detour = 1.0;            // weight of the push along an obstacle ahead (0: pedsim's
                                  // plain repulsion, in which a person can stall head-on)
  double lambda = 2.0;            // weight of the relative velocity in the interaction vector
  double gamma = 0.35;            // s, range of the interaction per unit interaction length
  double n = 2.0;                 // angular decay of the turning component
  double n_prime = 3.0;           // angular decay of the slowing component
  double social_range = 10.0;     // m, others farther than this exert nothing (nearer, what is
                                  // below exp(-9) of the weight is left out too)
  double period = 0.1;            // s, the people's time step (forces and motion); contacts
                                  // with the chair are checked at every physics sub-step
  double waypoint_radius = 0.3;   // m, a waypoint counts as reached within this distance
  double max_speed_factor = 1.3;  // a person never walks faster than this times their preferred
  double stride = 1.4;            // m, walked per gait cycle (the legs' swing; two steps)
  double leg_radius = 0.07;       // m, a leg disc (BodyModel::kLegs)
  double leg_spread = 0.1;        // m, each leg's offset sideways from the body's centre
  double leg_swing = 0.25;        // m, a leg's largest offset forward/back at 1.34 m/s
};

struct PeopleSpec {
  std::vector<PersonSpec> people;  // `people:`, as written
  std::vector<FlowSpec> flows;     // `flows:`, as written
  SocialForceSpec model;           // `social_force:` (defaults above)

  bool any() const { return !people.empty() || !flows.empty(); }
  // Slots a run needs: one per person and `max` per flow.
  int capacity() const {
    int n = static_cast<int>(people.size());
    for (const FlowSpec& f : flows) n += f.max;
    return n;
  }
};

}  // namespace cdds::sim
