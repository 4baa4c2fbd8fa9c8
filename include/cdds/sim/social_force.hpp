// The social force model of pedestrian motion: each person accelerates by
//   dv/dt = f_desired + f_social + f_obstacle
//   f_desired  = w_d (v0 e - v) / tau                           (Helbing and Molnar 1995)
//   f_social   = w_s sum_j [ -exp(-d/B - (n' B th)^2) t - sign(th) exp(-d/B - (n B th)^2) t_left ]
//                with D = lambda (v - v_j) + e_j, t = D / |D|, B = gamma |D|, th the angle from t
//                to e_j (the unit vector to j), d the distance to j    (Moussaid et al. 2009);
//                here d is the gap between the bodies and th is taken as 0 inside the angle
//                the two bodies subtend (ours: the model's points become discs)
//   f_obstacle = sum_o w_o exp(-(d_o - r) / sigma) n_o  over the obstacles within a range, each
//                at distance d_o along the unit normal n_o from it, r the person's radius
//                (Helbing, Farkas and Vicsek 2000's wall term and values)
//   f_detour   = w_t max(0, -n_o . e) |f_obstacle| t_o, t_o the tangent of the obstacle at its
//                nearest point, on the side of the obstacle's centre the person is on (straight
//                at it: to the walker's right): the part of the
//                repulsion that opposes the walk turned along the obstacle, so that a person
//                goes around a box or a still chair instead of stalling in front of it (ours)
// Parameters: SocialForceSpec (cdds/sim/people_spec.hpp); derivation and sources in
// docs/environment.md, "People". Pure functions of their arguments: deterministic.
#pragma once

#include <algorithm>
#include <cmath>

#include "cdds/sim/geometry.hpp"
#include "cdds/sim/people_spec.hpp"

namespace cdds::sim {

// atan2(y, x) within 1e-5 rad, a fifth of libm's cost: the interaction's angles and a person's
// heading need no more.
double fast_atan2(double y, double x);

// The desired force (m/s^2) toward `target` at `speed` (m/s); standing (speed 0) it brakes.
Vec2 desired_force(const SocialForceSpec& m, Vec2 position, Vec2 velocity, Vec2 target,
                   double speed);

// The force (m/s^2) another body at `other` moving at `other_velocity` exerts on a person at
// `position` moving at `velocity`; `other` is the other's centre (a person) or its nearest point
// (the chair). `radii` (m) is taken off the distance in the exponents: the sum of both radii
// for two people, the person's radius for the chair's nearest point. Zero beyond social_range
// or at zero distance.
Vec2 interaction_force(const SocialForceSpec& m, Vec2 position, Vec2 velocity, Vec2 other,
                       Vec2 other_velocity, double radii = 0);

// The repulsion (m/s^2) of an obstacle whose nearest point to the person's centre is `nearest`,
// for a person of `radius` (m).
Vec2 obstacle_force(const SocialForceSpec& m, Vec2 position, double radius, Vec2 nearest);

// The push (m/s^2) along an obstacle ahead for a person walking in unit direction `e` whom the
// obstacle repels with `repulsion` (obstacle_force()), `from_centre` the vector from the
// obstacle's centre to the person; zero when it does not oppose the walk.
Vec2 detour_force(const SocialForceSpec& m, Vec2 repulsion, Vec2 e, Vec2 from_centre);

// The point of rectangle `r` nearest to `p` (p itself when inside), and whether p is inside.
Vec2 nearest_point(const Rect& r, Vec2 p, bool* inside = nullptr);

// A rectangle with its rotation's cosine and sine and its bounding box, for many nearest-point
// queries (the crowd's walls and boxes).
struct RectQuery {
  Rect rect;
  double c = 1, s = 0;  // cos, sin of rect.angle
  Vec2 lo, hi;          // m, bounding box
  explicit RectQuery(const Rect& r);
  // A lower bound of the distance from p to the rectangle (0 inside its bounding box).
  double box_distance(Vec2 p) const {
    const double dx = std::max({lo.x - p.x, 0.0, p.x - hi.x});
    const double dy = std::max({lo.y - p.y, 0.0, p.y - hi.y});
    return std::sqrt(dx * dx + dy * dy);
  }
  Vec2 nearest(Vec2 p, bool* inside = nullptr) const;
};

}  // namespace cdds::sim
