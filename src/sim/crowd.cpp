#include "cdds/sim/crowd.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cdds/sim/social_force.hpp"

namespace cdds::sim {

namespace {

constexpr int kSpawnDraws = 20;        // tries to find a free spot for a flow person
constexpr double kSpawnGap = 0.1;      // m, free gap around a spawned person
constexpr double kChairSpawnGap = 0.5;  // m, nobody appears closer than this to the chair
constexpr double kTurnSpeed = 0.1;     // m/s, a person slower than this keeps their heading
constexpr double kContactRelease = 0.1;  // m, the gap that ends a contact with the chair
constexpr double kSpotReach = 0.5;     // m, a standing person pushed this far steps back at full speed
constexpr double kReferenceSpeed = 1.34;  // m/s, the legs swing leg_swing at this speed

Vec2 point_in(Vec2 lo, Vec2 hi, Rng& rng) {
  const double x = rng.uniform(lo.x, hi.x);
  return {x, rng.uniform(lo.y, hi.y)};
}

// Pushes a disc (centre p, radius r) out of rectangle `rect` to touching; removes the velocity
// component into it. Returns false if they did not overlap.
bool push_out(const RectQuery& box, double r, Vec2& p, Vec2& v) {
  if (box.box_distance(p) >= r) return false;
  const Rect& rect = box.rect;
  bool inside = false;
  const Vec2 q = box.nearest(p, &inside);
  Vec2 n;
  if (inside) {  // leave by the nearest side
    const double c = box.c, s = box.s;
    const double dx = p.x - rect.center.x, dy = p.y - rect.center.y;
    double u = c * dx + s * dy, w = -s * dx + c * dy;
    if (rect.half_w - std::abs(u) < rect.half_h - std::abs(w)) {
      const double sgn = u < 0 ? -1.0 : 1.0;
      u = sgn * (rect.half_w + r);
      n = {sgn * c, sgn * s};
    } else {
      const double sgn = w < 0 ? -1.0 : 1.0;
      w = sgn * (rect.half_h + r);
      n = {-sgn * s, sgn * c};
    }
    p = {rect.center.x + c * u - s * w, rect.center.y + s * u + c * w};
  } else {
    const Vec2 away = p - q;
    const double d = norm(away);
    if (d >= r) return false;
    n = d > 1e-12 ? (1 / d) * away : Vec2{1, 0};
    p = q + r * n;
  }
  const double vn = dot(v, n);
  if (vn < 0) v = v - vn * n;
  return true;
}

}  // namespace

double draw(const Draw& d, Rng& rng) {
  if (d.normal) return std::clamp(rng.normal(d.mean, d.sd), d.lo, d.hi);
  return d.hi > d.lo ? rng.uniform(d.lo, d.hi) : d.lo;
}

Crowd::Crowd(std::shared_ptr<const PeopleSpec> spec) : spec_(std::move(spec)) {
  if (!spec_) spec_ = std::make_shared<const PeopleSpec>();
}

int Crowd::active_count() const {
  int n = 0;
  for (const PersonState& p : slots_) n += p.active ? 1 : 0;
  return n;
}

void Crowd::reset(uint64_t seed, const std::vector<Rect>& obstacles, const ChairMotion& chair) {
  const PeopleSpec& s = *spec_;
  rng_.seed_with(seed);
  obstacles_.clear();
  for (const Rect& o : obstacles) obstacles_.emplace_back(o);
  slots_.assign(static_cast<size_t>(s.capacity()), PersonState{});
  drive_.assign(slots_.size(), Slot{});
  accel_.assign(slots_.size(), Vec2{});
  near_.resize(slots_.size());
  for (std::vector<int>& v : near_) {
    v.clear();
    v.reserve(obstacles.size());  // step() then allocates nothing
  }
  routes_.assign(s.people.size(), Route{});
  person_caused_ = 0;
  walking_lost_ = 0;
  next_walk_ = spec_->model.period;
  last_walk_ = 0;
  for (size_t i = 0; i < s.people.size(); ++i) {
    const PersonSpec& ps = s.people[i];
    PersonState& p = slots_[i];
    p.active = true;
    p.id = static_cast<int>(i);
    p.radius = draw(ps.radius, rng_);
    p.preferred_speed = draw(ps.speed, rng_);
    p.reacts = ps.reacts;
    p.body = ps.body;
    drive_[i].wait_until = ps.start_time + (ps.start_jitter > 0 ? rng_.uniform(0, ps.start_jitter) : 0);
    Route& r = routes_[i];
    for (const Waypoint& w : ps.route) {
      Vec2 at = w.at;
      if (ps.route_jitter > 0) {  // uniform in a disc
        const double rad = ps.route_jitter * std::sqrt(rng_.uniform());
        const double ang = rng_.uniform(-M_PI, M_PI);
        at = at + Vec2{rad * std::cos(ang), rad * std::sin(ang)};
      }
      r.points.push_back(at);
    }
    p.position = drive_[i].spot = r.points[0];
    r.target = r.points.size() > 1 ? 1 : 0;
    drive_[i].done = r.points.size() == 1;
    if (r.points.size() > 1) {
      const Vec2 d = r.points[1] - r.points[0];
      p.heading = std::atan2(d.y, d.x);
    }
  }
  next_id_ = static_cast<int>(s.people.size());
  flow_first_.clear();
  next_spawn_.clear();
  size_t first = s.people.size();
  for (size_t f = 0; f < s.flows.size(); ++f) {
    const FlowSpec& fs = s.flows[f];
    flow_first_.push_back(static_cast<int>(first));
    for (int k = 0; k < fs.max; ++k) drive_[first + static_cast<size_t>(k)].flow = static_cast<int>(f);
    first += static_cast<size_t>(fs.max);
    next_spawn_.push_back(fs.start_time - std::log(1 - rng_.uniform()) / fs.rate);
    // The initial people, each somewhere along the way from a spawn point to a goal.
    for (int k = 0; k < fs.initial && k < fs.max; ++k) {
      for (int attempt = 0; attempt < kSpawnDraws; ++attempt) {
        const bool back = fs.both_ways && rng_.uniform() < 0.5;
        const Vec2 a = back ? point_in(fs.to_lo, fs.to_hi, rng_) : point_in(fs.from_lo, fs.from_hi, rng_);
        const Vec2 b = back ? point_in(fs.from_lo, fs.from_hi, rng_) : point_in(fs.to_lo, fs.to_hi, rng_);
        const Vec2 at = a + rng_.uniform() * (b - a);
        const double radius = draw(fs.radius, rng_);
        if (!place_free(at, radius, chair, slots_.size())) continue;
        const size_t i = static_cast<size_t>(flow_first_[f] + k);
        slots_[i].radius = radius;
        start_flow_person(i, static_cast<int>(f), at, b, 0);
        break;
      }
    }
  }
}

bool Crowd::place_free(Vec2 p, double radius, const ChairMotion& chair, size_t skip) const {
  for (const RectQuery& o : obstacles_) {
    if (o.box_distance(p) >= radius + kSpawnGap) continue;
    bool inside = false;
    if (norm(p - o.nearest(p, &inside)) < radius + kSpawnGap || inside) return false;
  }
  for (size_t j = 0; j < slots_.size(); ++j)
    if (j != skip && slots_[j].active &&
        norm(p - slots_[j].position) < radius + slots_[j].radius + kSpawnGap)
      return false;
  bool inside = false;
  const Vec2 q = nearest_point(chair.footprint, p, &inside);
  return !inside && norm(p - q) >= radius + kChairSpawnGap;
}

void Crowd::start_flow_person(size_t i, int flow, Vec2 from, Vec2 to, double t) {
  const FlowSpec& fs = spec_->flows[static_cast<size_t>(flow)];
  PersonState& p = slots_[i];
  p.active = true;
  p.id = next_id_++;
  p.position = from;
  p.velocity = {0, 0};
  p.preferred_speed = draw(fs.speed, rng_);
  p.reacts = fs.reacts;
  p.body = fs.body;
  p.gait_phase = 0;
  p.walking = true;
  p.in_contact = false;
  const Vec2 d = to - from;
  p.heading = std::atan2(d.y, d.x);
  drive_[i].goal = to;
  drive_[i].wait_until = t;
  drive_[i].done = false;
}

void Crowd::spawn_flows(double t, double dt, const ChairMotion& chair) {
  const PeopleSpec& s = *spec_;
  for (size_t f = 0; f < s.flows.size(); ++f) {
    const FlowSpec& fs = s.flows[f];
    while (next_spawn_[f] <= t + dt) {
      next_spawn_[f] -= std::log(1 - rng_.uniform()) / fs.rate;
      size_t free_slot = slots_.size();
      for (int k = 0; k < fs.max; ++k) {
        const size_t i = static_cast<size_t>(flow_first_[f] + k);
        if (!slots_[i].active) {
          free_slot = i;
          break;
        }
      }
      if (free_slot == slots_.size()) continue;  // the flow is full: this arrival is skipped
      const bool back = fs.both_ways && rng_.uniform() < 0.5;
      const double radius = draw(fs.radius, rng_);
      const Vec2 goal = back ? point_in(fs.from_lo, fs.from_hi, rng_) : point_in(fs.to_lo, fs.to_hi, rng_);
      for (int attempt = 0; attempt < kSpawnDraws; ++attempt) {
        const Vec2 at = back ? point_in(fs.to_lo, fs.to_hi, rng_) : point_in(fs.from_lo, fs.from_hi, rng_);
        if (!place_free(at, radius, chair, free_slot)) continue;
        slots_[free_slot].radius = radius;
        start_flow_person(free_slot, static_cast<int>(f), at, goal, t);
        break;
      }
    }
  }
}

Vec2 Crowd::target_of(size_t i) const {
  if (drive_[i].flow >= 0) return drive_[i].goal;
  const Route& r = routes_[i];
  return r.points[static_cast<size_t>(r.target)];
}

void Crowd::arrive(size_t i, double t) {
  PersonState& p = slots_[i];
  Slot& d = drive_[i];
  if (d.flow >= 0) {  // a flow person leaves the world
    p.active = false;
    p.walking = false;
    return;
  }
  const PersonSpec& ps = spec_->people[i];
  Route& r = routes_[i];
  const int n = static_cast<int>(r.points.size());
  const double pause = ps.route[static_cast<size_t>(r.target)].pause;
  d.spot = r.points[static_cast<size_t>(r.target)];
  switch (ps.mode) {
    case RouteMode::kOnce:
      if (r.target == n - 1) d.done = true;
      else ++r.target;
      break;
    case RouteMode::kLoop: r.target = (r.target + 1) % n; break;
    case RouteMode::kBack:
      if (r.target + r.direction < 0 || r.target + r.direction >= n) r.direction = -r.direction;
      r.target += r.direction;
      break;
  }
  if (d.done || pause > 0) {
    p.walking = false;
    d.wait_until = t + pause;
  }
}

// Every person's acceleration from the state now (so that the order of the people does not
// matter).
void Crowd::compute_forces(const ChairMotion& chair, const RectQuery& footprint) {
  const SocialForceSpec& m = spec_->model;
  const size_t n = slots_.size();
  // Person on person: the force j exerts on i is minus the one i exerts on j (the interaction
  // vector, its angle and range change sign together), so each pair is computed once.
  for (size_t i = 0; i < n; ++i) accel_[i] = {0, 0};
  for (size_t i = 0; i < n; ++i) {
    const PersonState& p = slots_[i];
    if (!p.active) continue;
    for (size_t j = i + 1; j < n; ++j) {
      const PersonState& q = slots_[j];
      if (!q.active || (!p.walking && !q.walking)) continue;  // two standing keep their places
      const Vec2 f = interaction_force(m, p.position, p.velocity, q.position, q.velocity,
                                       p.radius + q.radius);
      accel_[i] = accel_[i] + f;
      accel_[j] = accel_[j] - f;
    }
  }
  for (size_t i = 0; i < n; ++i) {
    const PersonState& p = slots_[i];
    if (!p.active) continue;
    // Walking, toward the target; standing, back to their spot if someone pushed them off it
    // (slowing within kSpotReach of it).
    const Vec2 target = p.walking ? target_of(i) : drive_[i].flow >= 0 ? p.position : drive_[i].spot;
    const double speed = p.walking ? p.preferred_speed
                                   : p.preferred_speed * std::min(1.0, norm(target - p.position) / kSpotReach);
    Vec2 f = desired_force(m, p.position, p.velocity, target, speed);
    Vec2 e{0, 0};  // the way they want to go
    if (p.walking && norm(target - p.position) > 1e-9)
      e = (1 / norm(target - p.position)) * (target - p.position);
    f = f + accel_[i];  // the people's, summed below before this loop
    if (p.reacts == Reaction::kYield) {
      const Vec2 q = footprint.nearest(p.position);
      f = f + interaction_force(m, p.position, p.velocity, q, chair.velocity_at(q), p.radius);
      const Vec2 away = obstacle_force(m, p.position, p.radius, q);
      f = f + away + detour_force(m, away, e, p.position - chair.center);
    }
    // The walls and boxes near enough to matter (the separation after the move looks no
    // farther; a person moves at most max_speed_factor * 3 m/s * period).
    std::vector<int>& near = near_[i];
    near.clear();
    const double reach = p.radius + std::max(m.obstacle_range, 0.0) +
                         m.max_speed_factor * 3.0 * m.period;
    for (size_t k = 0; k < obstacles_.size(); ++k)
      if (obstacles_[k].box_distance(p.position) < reach) near.push_back(static_cast<int>(k));
    if (p.walking) {  // walls do not push a standing person about
      for (const int k : near) {
        const RectQuery& o = obstacles_[static_cast<size_t>(k)];
        if (o.box_distance(p.position) - p.radius > m.obstacle_range) continue;
        const Vec2 q = o.nearest(p.position);
        if (norm(p.position - q) - p.radius > m.obstacle_range) continue;
        const Vec2 away = obstacle_force(m, p.position, p.radius, q);
        f = f + away + detour_force(m, away, e, p.position - o.rect.center);
      }
    }
    accel_[i] = f;
  }
}

bool Crowd::step(double t, double dt, const ChairMotion& chair) {
  if (slots_.empty()) return false;
  const RectQuery footprint(chair.footprint);
  // The people walk at the crowd's period (the sub-step that reaches it moves them over the
  // time since they last moved); the chair meets them where they are at every sub-step.
  const double now = t + dt;
  if (now >= next_walk_ - 1e-9) {
    walk(last_walk_, now - last_walk_, chair, footprint);
    last_walk_ = now;
    next_walk_ += spec_->model.period;
  }
  return chair_contacts(chair, footprint);
}

void Crowd::walk(double t, double dt, const ChairMotion& chair, const RectQuery& footprint) {
  const SocialForceSpec& m = spec_->model;
  spawn_flows(t, dt, chair);
  const size_t n = slots_.size();
  for (size_t i = 0; i < n; ++i) {
    PersonState& p = slots_[i];
    if (p.active && !p.walking && !drive_[i].done && t >= drive_[i].wait_until) p.walking = true;
  }
  compute_forces(chair, footprint);
  for (size_t i = 0; i < n; ++i) {
    PersonState& p = slots_[i];
    if (!p.active) continue;
    p.velocity = p.velocity + dt * accel_[i];
    const double v = norm(p.velocity), v_max = m.max_speed_factor * p.preferred_speed;
    if (v > v_max) p.velocity = (v_max / v) * p.velocity;
    p.position = p.position + dt * p.velocity;
  }
  separate();
  for (size_t i = 0; i < n; ++i) {
    PersonState& p = slots_[i];
    if (!p.active) continue;
    const double v = norm(p.velocity);
    if (v > kTurnSpeed) p.heading = fast_atan2(p.velocity.y, p.velocity.x);
    p.gait_phase += 2 * M_PI * v * dt / m.stride;
    while (p.gait_phase >= 2 * M_PI) p.gait_phase -= 2 * M_PI;
    if (!p.walking) continue;
    const Vec2 to = target_of(i) - p.position;
    const double d = norm(to);
    if (d > 1e-9)
      walking_lost_ += std::max(0.0, p.preferred_speed - dot(p.velocity, (1 / d) * to)) * dt;
    if (d < m.waypoint_radius) arrive(i, t + dt);
  }
}

void Crowd::separate() {
  const size_t n = slots_.size();
  for (size_t i = 0; i < n; ++i) {
    PersonState& p = slots_[i];
    if (!p.active) continue;
    for (const int k : near_[i])
      push_out(obstacles_[static_cast<size_t>(k)], p.radius, p.position, p.velocity);
  }
  for (size_t i = 0; i < n; ++i) {  // people apart, half the overlap each
    if (!slots_[i].active) continue;
    for (size_t j = i + 1; j < n; ++j) {
      if (!slots_[j].active) continue;
      PersonState& a = slots_[i];
      PersonState& b = slots_[j];
      const Vec2 ab = b.position - a.position;
      const double reach = a.radius + b.radius;
      if (dot(ab, ab) >= reach * reach) continue;
      const double d = norm(ab), overlap = reach - d;
      const Vec2 u = d > 1e-12 ? (1 / d) * ab : Vec2{1, 0};
      a.position = a.position - (overlap / 2) * u;
      b.position = b.position + (overlap / 2) * u;
    }
  }
}

bool Crowd::chair_contacts(const ChairMotion& chair, const RectQuery& footprint) {
  const size_t n = slots_.size();
  bool chair_caused = false;
  for (size_t i = 0; i < n; ++i) {
    PersonState& p = slots_[i];
    if (!p.active) continue;
    bool inside = false;
    const Vec2 q = footprint.nearest(p.position, &inside);
    const Vec2 away = p.position - q;
    const double d = norm(away);
    if (!inside && d > p.radius + 1e-9) {
      // A contact ends once they are kContactRelease apart (not at every sub-step a person
      // walking at the back of a moving chair is pushed clear and catches up again).
      if (d > p.radius + kContactRelease) p.in_contact = false;
      continue;
    }
    Vec2 normal = inside || d < 1e-12 ? p.position - chair.center : away;
    normal = (1 / std::max(norm(normal), 1e-12)) * normal;
    const Vec2 vq = chair.velocity_at(q);
    if (dot(vq, normal) > kChairCausedSpeed) chair_caused = true;
    else if (!p.in_contact) ++person_caused_;
    p.in_contact = true;
    // Out of the footprint, and not moving into it faster than the chair moves away.
    Vec2 v_rel = p.velocity - vq;
    push_out(footprint, p.radius, p.position, v_rel);
    p.velocity = v_rel + vq;
  }
  return chair_caused;
}

void Crowd::visible_circles(std::vector<Circle>& out) const {
  out.clear();
  const SocialForceSpec& m = spec_->model;
  for (const PersonState& p : slots_) {
    if (!p.active) continue;
    if (p.body == BodyModel::kDisc) {
      out.push_back({p.position, p.radius});
      continue;
    }
    const double c = std::cos(p.heading), s = std::sin(p.heading);
    const double speed = std::min(1.0, norm(p.velocity) / kReferenceSpeed);
    const double swing = m.leg_swing * speed * std::sin(p.gait_phase);
    for (const double side : {1.0, -1.0}) {
      const double fwd = side * swing, left = side * m.leg_spread;
      out.push_back({{p.position.x + c * fwd - s * left, p.position.y + s * fwd + c * left},
                     m.leg_radius});
    }
  }
}

double Crowd::distance_to(const Rect& footprint) const {
  double best = std::numeric_limits<double>::infinity();
  for (const PersonState& p : slots_) {
    if (!p.active) continue;
    bool inside = false;
    const Vec2 q = nearest_point(footprint, p.position, &inside);
    best = std::min(best, inside ? 0.0 : std::max(0.0, norm(p.position - q) - p.radius));
  }
  return best;
}

}  // namespace cdds::sim
