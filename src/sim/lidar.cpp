#include "lidar.hpp"

#include <algorithm>
#include <cmath>

namespace cdds::sim::detail {

ObstaclePoly::ObstaclePoly(const Rect& r, bool is_glass) : glass(is_glass) {
  const auto c = r.corners();
  lo.Set(1e30f, 1e30f);
  hi.Set(-1e30f, -1e30f);
  for (int i = 0; i < 4; ++i) {
    v[i].Set(static_cast<float>(c[i].x), static_cast<float>(c[i].y));
    lo = b2Min(lo, v[i]);
    hi = b2Max(hi, v[i]);
  }
}

namespace {

// Distance from p to a convex CCW quadrilateral; 0 inside.
float point_polygon_distance(const b2Vec2& p, const b2Vec2* v) {
  bool inside = true;
  float best = 1e30f;
  for (int k = 0; k < 4; ++k) {
    const b2Vec2 a = v[k], b = v[(k + 1) % 4];
    const b2Vec2 e = b - a, w = p - a;
    if (b2Cross(e, w) < 0) inside = false;
    const float t = std::clamp(b2Dot(w, e) / b2Dot(e, e), 0.f, 1.f);
    best = std::min(best, (w - t * e).Length());
  }
  return inside ? 0.f : best;
}

// The fixture-skipping, clipping callback of scan_world().
class ClosestHit : public b2RayCastCallback {
 public:
  explicit ClosestHit(uint16 skip) : skip_(skip) {}
  // -1: ignore this fixture (the chair); fraction: clip the ray to this hit.
  float ReportFixture(b2Fixture* f, const b2Vec2&, const b2Vec2&, float fraction) override {
    if (f->GetFilterData().categoryBits & skip_) return -1.f;
    fraction_ = fraction;
    return fraction;
  }
  float fraction_ = 1.f;

 private:
  uint16 skip_;
};

}  // namespace

LidarScanner::LidarScanner(const LidarSpec& spec, const LidarFaults& faults)
    : spec_(spec), faults_(faults), step_(spec.fov / spec.beams) {
  cos_.resize(spec.beams);
  sin_.resize(spec.beams);
  for (int i = 0; i < spec.beams; ++i) {
    cos_[i] = static_cast<float>(std::cos(beam_angle(i)));
    sin_[i] = static_cast<float>(std::sin(beam_angle(i)));
  }
}

double LidarScanner::beam_angle(int i) const { return -spec_.fov / 2 + (i + 0.5) * step_; }

b2Vec2 LidarScanner::origin(const b2Transform& chair) const {
  return b2Mul(chair, b2Vec2(static_cast<float>(spec_.mount_x), static_cast<float>(spec_.mount_y)));
}

void LidarScanner::scan_circles(const b2Transform& chair, const std::vector<Circle>& people,
                                bool spans, float* out, float* cos_hit) const {
  const int n = spec_.beams;
  const double rmax = spec_.range_max;
  const b2Vec2 of = origin(chair);
  const double ox = of.x, oy = of.y;
  const double heading = std::atan2(chair.q.s, chair.q.c);
  for (const Circle& c : people) {
    const double cx = c.center.x - ox, cy = c.center.y - oy;
    const double dist = std::hypot(cx, cy);
    if (dist - c.radius >= rmax) continue;
    int i0 = 0, i1 = n - 1;
    if (spans && dist > c.radius) {  // the beams the disc can cover, one of margin each side
      const double rel = std::remainder(std::atan2(cy, cx) - heading, 2 * M_PI);
      const double half = std::asin(c.radius / dist);
      i0 = n, i1 = -1;
      for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
        const double a0 = rel - half + shift + spec_.fov / 2, a1 = rel + half + shift + spec_.fov / 2;
        const int lo = std::max(0, static_cast<int>(std::floor(a0 / step_ - 0.5)));
        const int hi = std::min(n - 1, static_cast<int>(std::ceil(a1 / step_ - 0.5)));
        if (lo <= hi) i0 = std::min(i0, lo), i1 = std::max(i1, hi);
      }
    }
    for (int i = i0; i <= i1; ++i) {
      const double dx = static_cast<double>(chair.q.c) * cos_[i] - static_cast<double>(chair.q.s) * sin_[i];
      const double dy = static_cast<double>(chair.q.s) * cos_[i] + static_cast<double>(chair.q.c) * sin_[i];
      const double b = dx * cx + dy * cy;
      if (dist <= c.radius) {  // the sensor inside a body: it sees nothing on that side
        if (b > 0) out[i] = static_cast<float>(spec_.range_min);
        continue;
      }
      const double disc = b * b - (dist * dist - c.radius * c.radius);
      if (disc < 0) continue;
      const double t = b - std::sqrt(disc);
      if (t <= 0 || t >= out[i]) continue;
      out[i] = static_cast<float>(t);
      if (cos_hit) cos_hit[i] = static_cast<float>(-(dx * (dx * t - cx) + dy * (dy * t - cy)) / c.radius);
    }
  }
}

void LidarScanner::scan(const b2Transform& chair, const std::vector<ObstaclePoly>& obstacles,
                        const std::vector<Circle>& people, float* out) {
  const int n = spec_.beams;
  const float rmax = static_cast<float>(spec_.range_max);
  const b2Vec2 o = origin(chair);
  const double heading = std::atan2(chair.q.s, chair.q.c);
  for (int i = 0; i < n; ++i) out[i] = rmax;
  const bool incidence = faults_.incidence_max > 0;
  if (incidence) cos_hit_.assign(static_cast<size_t>(n), 1.f);

  // Candidates: obstacles within range, not containing the sensor, with the beams they span.
  order_.clear();
  lo_.resize(obstacles.size());
  hi_.resize(obstacles.size());
  dist_.resize(obstacles.size());
  for (size_t k = 0; k < obstacles.size(); ++k) {
    const ObstaclePoly& p = obstacles[k];
    if (p.glass && !(faults_.glass_return > 0)) continue;  // glass returns nothing
    const float d = point_polygon_distance(o, p.v);
    if (d <= 0.f || d >= rmax) continue;
    const b2Vec2 c = 0.25f * (p.v[0] + p.v[1] + p.v[2] + p.v[3]);
    const double ac = std::atan2(c.y - o.y, c.x - o.x);
    double dmin = 0, dmax = 0;
    for (int j = 0; j < 4; ++j) {
      const double a = std::atan2(p.v[j].y - o.y, p.v[j].x - o.x);
      const double dl = std::remainder(a - ac, 2 * M_PI);
      dmin = std::min(dmin, dl);
      dmax = std::max(dmax, dl);
    }
    // Span relative to the heading, in [-pi, pi) up to the wrap handled below.
    const double rel = std::remainder(ac - heading, 2 * M_PI);
    int best_lo = n, best_hi = -1;
    for (double shift : {-2 * M_PI, 0.0, 2 * M_PI}) {
      const double a0 = rel + dmin + shift, a1 = rel + dmax + shift;
      // Beam i covers angle -fov/2 + (i + 0.5) step; one beam of margin each side.
      const int i0 = std::max(0, static_cast<int>(std::floor((a0 + spec_.fov / 2) / step_ - 0.5)));
      const int i1 = std::min(n - 1, static_cast<int>(std::ceil((a1 + spec_.fov / 2) / step_ - 0.5)));
      if (i0 <= i1) {
        best_lo = std::min(best_lo, i0);
        best_hi = std::max(best_hi, i1);
      }
    }
    if (best_lo > best_hi) continue;
    lo_[k] = best_lo;
    hi_[k] = best_hi;
    dist_[k] = d;
    order_.push_back(static_cast<int>(k));
  }
  std::sort(order_.begin(), order_.end(), [&](int a, int b) { return dist_[a] < dist_[b]; });

  b2RayCastInput in;
  in.p1 = o;
  b2RayCastOutput hit;
  const float cos_glass = static_cast<float>(std::cos(faults_.glass_return));
  for (int k : order_) {
    const b2Fixture* f = obstacles[k].fixture;
    const bool glass = obstacles[k].glass;
    const float d = dist_[k];
    for (int i = lo_[k]; i <= hi_[k]; ++i) {
      if (out[i] <= d) continue;  // already shorter than this obstacle can be
      const float dx = chair.q.c * cos_[i] - chair.q.s * sin_[i];
      const float dy = chair.q.s * cos_[i] + chair.q.c * sin_[i];
      in.p2.Set(o.x + rmax * dx, o.y + rmax * dy);
      in.maxFraction = out[i] / rmax;
      if (f->RayCast(&hit, in, 0)) {
        // Glass away from normal incidence: the beam goes on to what is behind it.
        if (glass && -(dx * hit.normal.x + dy * hit.normal.y) < cos_glass) continue;
        out[i] = hit.fraction * rmax;
        if (incidence) cos_hit_[i] = -(dx * hit.normal.x + dy * hit.normal.y);
      }
    }
  }
  if (!people.empty()) scan_circles(chair, people, true, out, incidence ? cos_hit_.data() : nullptr);
  if (incidence) {
    const float cos_max = static_cast<float>(std::cos(faults_.incidence_max));
    for (int i = 0; i < n; ++i)
      if (out[i] < rmax && cos_hit_[i] < cos_max) out[i] = rmax;
  }
  const float rmin = static_cast<float>(spec_.range_min);
  for (int i = 0; i < n; ++i) out[i] = std::clamp(out[i], rmin, rmax);
}

void LidarScanner::scan_world(const b2World& world, const b2Transform& chair,
                              uint16 chair_category, const std::vector<Circle>& people,
                              float* out) const {
  const float rmax = static_cast<float>(spec_.range_max);
  const float rmin = static_cast<float>(spec_.range_min);
  const b2Vec2 o = origin(chair);
  ClosestHit cb(chair_category);
  for (int i = 0; i < spec_.beams; ++i) {
    const float dx = chair.q.c * cos_[i] - chair.q.s * sin_[i];
    const float dy = chair.q.s * cos_[i] + chair.q.c * sin_[i];
    cb.fraction_ = 1.f;
    world.RayCast(&cb, o, b2Vec2(o.x + rmax * dx, o.y + rmax * dy));
    out[i] = cb.fraction_ * rmax;
  }
  scan_circles(chair, people, false, out, nullptr);
  for (int i = 0; i < spec_.beams; ++i) out[i] = std::clamp(out[i], rmin, rmax);
}

void LidarScanner::add_noise(Rng& rng, float* out) const {
  if (spec_.noise_sigma <= 0) return;
  const float rmax = static_cast<float>(spec_.range_max);
  const float rmin = static_cast<float>(spec_.range_min);
  // Marsaglia's polar method: two normals per accepted pair of uniforms, no trigonometry.
  for (int i = 0; i < spec_.beams; i += 2) {
    double u, v, s;
    do {
      u = 2 * rng.uniform() - 1;
      v = 2 * rng.uniform() - 1;
      s = u * u + v * v;
    } while (s >= 1 || s == 0);
    const double f = spec_.noise_sigma * std::sqrt(-2 * std::log(s) / s);
    if (out[i] < rmax) out[i] = std::clamp(out[i] + static_cast<float>(f * u), rmin, rmax);
    if (i + 1 < spec_.beams && out[i + 1] < rmax)
      out[i + 1] = std::clamp(out[i + 1] + static_cast<float>(f * v), rmin, rmax);
  }
}

void LidarScanner::add_faults(Rng& rng, float* out) const {
  const int n = spec_.beams;
  const float rmax = static_cast<float>(spec_.range_max);
  if (faults_.dropout > 0) {
    for (int i = 0; i < n; ++i)
      if (rng.uniform() < faults_.dropout) out[i] = rmax;
  }
  if (faults_.burst_share > 0) {
    const double start = faults_.burst_share / faults_.burst_beams;
    int blind = 0;  // beams of the burst under way still to blind
    for (int i = 0; i < n; ++i) {
      if (rng.uniform() < start) blind = faults_.burst_beams;
      if (blind > 0) {
        out[i] = rmax;
        --blind;
      }
    }
  }
  if (faults_.spurious > 0) {
    const float rmin = static_cast<float>(spec_.range_min);
    for (int i = 0; i < n; ++i)
      if (rng.uniform() < faults_.spurious) out[i] = rmin;
  }
}

}  // namespace cdds::sim::detail
