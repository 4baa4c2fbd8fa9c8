// The people of one episode: who is in the world, where, how fast, and the contacts between them
// and the chair. Each person follows the social force model (cdds/sim/social_force.hpp) toward
// their next waypoint (or a flow's goal), integrated with semi-implicit Euler at the crowd's
// period (0.1 s, the control period: the sub-step that completes a period moves them), and
// the chair meets them at every sub-step; bodies do not overlap walls, boxes, each other or the chair (a contact pushes the
// person out and stops their motion into it; the chair is not pushed). A contact with the chair
// is chair-caused when the chair's footprint moves toward the person at the contact point faster
// than kChairCausedSpeed, person-caused otherwise (docs/environment.md, "People").
//
// Every draw (speed, radius, start, route jitter, flow spawns) comes from the crowd's own random
// stream, seeded at reset; step() draws only for flow spawns and allocates nothing. A world
// without people gives an empty crowd whose step does nothing.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "cdds/core/rng.hpp"
#include "cdds/sim/geometry.hpp"
#include "cdds/sim/people_spec.hpp"
#include "cdds/sim/social_force.hpp"

namespace cdds::sim {

// m/s: a chair moving toward a person faster than this at a contact caused it.
constexpr double kChairCausedSpeed = 0.05;

// The chair as the people see it during a sub-step.
struct ChairMotion {
  Rect footprint;      // m, world frame
  Vec2 center;         // m, point O
  Vec2 velocity;       // m/s, of point O, world frame
  double omega = 0;    // rad/s
  // m/s, the footprint's velocity at point p (O's velocity plus omega x (p - O)).
  Vec2 velocity_at(Vec2 p) const {
    return {velocity.x - omega * (p.y - center.y), velocity.y + omega * (p.x - center.x)};
  }
};

// One slot of the crowd: a person, or nobody (active == false).
struct PersonState {
  bool active = false;     // in the world now
  int id = -1;             // distinct per person of a run: people by their index, flow people
                           // from people.size() on, in spawn order
  Vec2 position;           // m, body centre
  Vec2 velocity;           // m/s
  double heading = 0;      // rad, the direction they face (their last walking direction)
  double radius = 0.25;    // m, body radius
  double preferred_speed = 1.34;  // m/s
  Reaction reacts = Reaction::kYield;
  BodyModel body = BodyModel::kDisc;
  double gait_phase = 0;   // rad, the legs' swing
  bool walking = false;    // false while waiting for their start, pausing, or done
  bool in_contact = false;  // touching the chair now
};

// A disc the LiDAR sees (a body or a leg).
struct Circle {
  Vec2 center;    // m
  double radius;  // m
};

class Crowd {
 public:
  explicit Crowd(std::shared_ptr<const PeopleSpec> spec);

  // New episode at time 0: every person at their start, the flows' initial people placed.
  // `obstacles` are this episode's walls, door pieces and boxes (copied); `chair` where the
  // chair starts.
  void reset(uint64_t seed, const std::vector<Rect>& obstacles, const ChairMotion& chair);
  // One physics sub-step from `t` to `t + dt` s, the chair as given (already moved in it): the
  // people walk when a period completes, then the contacts with the chair are settled.
  // Returns true if a chair-caused contact happened.
  bool step(double t, double dt, const ChairMotion& chair);

  const std::vector<PersonState>& people() const { return slots_; }
  bool empty() const { return slots_.empty(); }
  int active_count() const;
  // Person-caused contacts begun since reset.
  int person_caused_contacts() const { return person_caused_; }
  // m: the walking the people lost since reset: the integral over time, summed over the walking
  // people, of max(0, preferred speed - speed along their desired direction).
  double walking_lost() const { return walking_lost_; }
  // The discs the LiDAR sees now, appended to `out` (cleared first).
  void visible_circles(std::vector<Circle>& out) const;
  // m: distance from `footprint` to the nearest person's body (0 if touching, +inf if nobody).
  double distance_to(const Rect& footprint) const;

 private:
  struct Route {       // per slot of a person on a route: this run's waypoints
    std::vector<Vec2> points;
    int target = 0;       // waypoint walked to
    int direction = 1;    // +1 along the route, -1 back
  };
  struct Slot {        // per slot: what drives the person
    double wait_until = 0;  // s, standing until then (start time, pause)
    bool done = false;      // a person on a route at its end (once)
    Vec2 goal;              // flow people: where they walk to
    Vec2 spot;              // where a person on a route stands while not walking
    int flow = -1;          // index of its flow, -1 for a person on a route
  };

  Vec2 target_of(size_t i) const;
  void arrive(size_t i, double t);
  void spawn_flows(double t, double dt, const ChairMotion& chair);
  bool place_free(Vec2 p, double radius, const ChairMotion& chair, size_t skip) const;
  void start_flow_person(size_t i, int flow, Vec2 from, Vec2 to, double t);
  // One walk of the crowd over dt s from time t: spawns, forces, motion, walls and one another.
  void walk(double t, double dt, const ChairMotion& chair, const RectQuery& footprint);
  void compute_forces(const ChairMotion& chair, const RectQuery& footprint);
  void separate();  // out of walls, boxes and one another
  // The contacts with the chair now; true if one is chair-caused.
  bool chair_contacts(const ChairMotion& chair, const RectQuery& footprint);

  std::shared_ptr<const PeopleSpec> spec_;
  std::vector<RectQuery> obstacles_;
  std::vector<PersonState> slots_;
  std::vector<Slot> drive_;
  std::vector<Route> routes_;           // one per spec person (slots 0 .. people.size())
  std::vector<int> flow_first_;         // first slot of each flow
  std::vector<double> next_spawn_;      // s, per flow
  std::vector<Vec2> accel_;             // per-walk scratch (m/s^2)
  std::vector<std::vector<int>> near_;  // per slot, the obstacles near it at the last walk
  Rng rng_;
  int next_id_ = 0;
  int person_caused_ = 0;
  double walking_lost_ = 0;
  double next_walk_ = 0;  // s, when the people walk next
  double last_walk_ = 0;  // s, when they last did
};

// A value of `d` drawn from `rng` (cdds/sim/people_spec.hpp, Draw).
double draw(const Draw& d, Rng& rng);

}  // namespace cdds::sim
