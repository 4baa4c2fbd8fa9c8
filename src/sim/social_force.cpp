#include "cdds/sim/social_force.hpp"

#include <algorithm>

namespace cdds::sim {

namespace {

constexpr double kNegligible = 9.0;  // an interaction below exp(-9) = 1.2e-4 of its weight is 0

}  // namespace

// atan2 within 1e-5 rad (a minimax polynomial for atan on [0, 1], then the octant): the
// interaction's angles need no more, and it costs a fifth of libm's.
double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay);
  if (hi == 0) return 0;
  const double a = std::min(ax, ay) / hi, a2 = a * a;
  double r = a * (0.99997726 + a2 * (-0.33262347 + a2 * (0.19354346 + a2 * (-0.11643287 +
             a2 * (0.05265332 + a2 * -0.01172120)))));
  if (ay > ax) r = M_PI / 2 - r;
  if (x < 0) r = M_PI - r;
  return y < 0 ? -r : r;
}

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
  const double d2 = dot(diff, diff);
  if (d2 < 1e-18 || d2 > m.social_range * m.social_range) return {0, 0};
  const double d = std::sqrt(d2);
  const Vec2 e = (1 / d) * diff;
  const Vec2 interaction = m.lambda * (velocity - other_velocity) + e;
  const double len = norm(interaction);
  if (len < 1e-9) return {0, 0};
  const double b = m.gamma * len;
  const double gap = std::max(0.0, d - radii);
  if (gap > kNegligible * b) return {0, 0};  // below exp(-kNegligible) of its weight
  const Vec2 t = (1 / len) * interaction;
  const Vec2 t_left{-t.y, t.x};
  // The signed angle from t to e, in (-pi, pi].
  double theta = fast_atan2(t.x * e.y - t.y * e.x, dot(t, e));
  // Bodies, not points: within the angle the two bodies subtend, a course is a collision course
  // (theta counts as 0 there); the turning side stays theta's.
  const double cone = radii <= 0 ? 0.0
                      : radii >= d ? M_PI / 2
                                   : fast_atan2(radii, std::sqrt(d * d - radii * radii));
  const double sign = theta > 0 ? 1.0 : theta < 0 ? -1.0 : 0.0;
  theta = sign * std::max(0.0, std::abs(theta) - cone);
  const double turn_arg = (m.n * b * theta) * (m.n * b * theta);
  const double slow_arg = (m.n_prime * b * theta) * (m.n_prime * b * theta);
  if (gap / b + std::min(turn_arg, slow_arg) > kNegligible) return {0, 0};  // off a collision course
  const double slow = -std::exp(-gap / b - slow_arg);
  const double turn = -sign * std::exp(-gap / b - turn_arg);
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

namespace {

Vec2 nearest_in(const Rect& r, double c, double s, Vec2 p, bool* inside) {
  const double dx = p.x - r.center.x, dy = p.y - r.center.y;
  const double u = c * dx + s * dy, v = -s * dx + c * dy;
  const bool in = std::abs(u) <= r.half_w && std::abs(v) <= r.half_h;
  if (inside) *inside = in;
  if (in) return p;
  const double cu = std::clamp(u, -r.half_w, r.half_w), cv = std::clamp(v, -r.half_h, r.half_h);
  return {r.center.x + c * cu - s * cv, r.center.y + s * cu + c * cv};
}

}  // namespace

Vec2 nearest_point(const Rect& r, Vec2 p, bool* inside) {
  return nearest_in(r, std::cos(r.angle), std::sin(r.angle), p, inside);
}

RectQuery::RectQuery(const Rect& r) : rect(r), c(std::cos(r.angle)), s(std::sin(r.angle)) {
  lo = hi = r.center;
  for (const Vec2& k : r.corners()) {
    lo = {std::min(lo.x, k.x), std::min(lo.y, k.y)};
    hi = {std::max(hi.x, k.x), std::max(hi.y, k.y)};
  }
}

Vec2 RectQuery::nearest(Vec2 p, bool* inside) const { return nearest_in(rect, c, s, p, inside); }

}  // namespace cdds::sim
