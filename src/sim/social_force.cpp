#include "cdds/sim/social_force.hpp"

#include <algorithm>

namespace cdds::sim {

Vec2 desired_force(const SocialForceSpec& m, Vec2 position, Vec2 velocity, Vec2 target,
                   double speed) {
  Vec2 want{0, 0};
  const Vec2 to = target - position;
  const double d = norm(to);
  if (speed > 0 && d > 1e-9) want = (speed / d) * to;
  return (m.factor_desired / m.relaxation_time) * (want - velocity);
}

Vec2 interaction_force(const SocialForceSpec& m, Vec2 position, Vec2 velocity, Vec2 other,
                       Vec2 other_velocity, double radii) {
  const Vec2 diff = other - position;
  const double d = norm(diff);
  if (d < 1e-9 || d > m.social_range) return {0, 0};
  const Vec2 e = (1 / d) * diff;
  const Vec2 interaction = m.lambda * (velocity - other_velocity) + e;
  const double len = norm(interaction);
  if (len < 1e-9) return {0, 0};
  const Vec2 t = (1 / len) * interaction;
  const Vec2 t_left{-t.y, t.x};
  // The signed angle from t to e, in (-pi, pi].
  double theta = std::atan2(t.x * e.y - t.y * e.x, dot(t, e));
  const double b = m.gamma * len;
  const double gap = std::max(0.0, d - radii);
  // Bodies, not points: within the angle the two bodies subtend, a course is a collision course
  // (theta counts as 0 there); the turning side stays theta's.
  const double cone = radii > 0 ? std::asin(std::min(1.0, radii / d)) : 0.0;
  const double sign = theta > 0 ? 1.0 : theta < 0 ? -1.0 : 0.0;
  theta = sign * std::max(0.0, std::abs(theta) - cone);
  const double slow = -std::exp(-gap / b - (m.n_prime * b * theta) * (m.n_prime * b * theta));
  const double turn = -sign * std::exp(-gap / b - (m.n * b * theta) * (m.n * b * theta));
  return m.factor_social * (slow * t + turn * t_left);
}

Vec2 obstacle_force(const SocialForceSpec& m, Vec2 position, double radius, Vec2 nearest) {
  const Vec2 away = position - nearest;
  const double d = norm(away);
  if (d < 1e-9) return {0, 0};
  const double gap = std::max(0.0, d - radius);
  return (m.factor_obstacle * std::exp(-gap / m.sigma_obstacle) / d) * away;
}

Vec2 detour_force(const SocialForceSpec& m, Vec2 repulsion, Vec2 e, Vec2 from_centre) {
  const double f = norm(repulsion);
  if (f < 1e-12 || m.detour <= 0) return {0, 0};
  const Vec2 n = (1 / f) * repulsion;
  const double against = -dot(n, e);
  if (against <= 0) return {0, 0};
  Vec2 t{-n.y, n.x};
  // Around on the side of the obstacle's centre the person is on; straight at it, to the right.
  const double side = dot(t, from_centre);
  const bool flip = std::abs(side) > 1e-6 * norm(from_centre) ? side < 0 : e.x * t.y - e.y * t.x > 0;
  if (flip) t = {n.y, -n.x};
  return (m.detour * against * f) * t;
}

Vec2 nearest_point(const Rect& r, Vec2 p, bool* inside) {
  const double c = std::cos(r.angle), s = std::sin(r.angle);
  const double dx = p.x - r.center.x, dy = p.y - r.center.y;
  const double u = c * dx + s * dy, v = -s * dx + c * dy;
  const bool in = std::abs(u) <= r.half_w && std::abs(v) <= r.half_h;
  if (inside) *inside = in;
  if (in) return p;
  const double cu = std::clamp(u, -r.half_w, r.half_w), cv = std::clamp(v, -r.half_h, r.half_h);
  return {r.center.x + c * cu - s * cv, r.center.y + s * cu + c * cv};
}

}  // namespace cdds::sim
