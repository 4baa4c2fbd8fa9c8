#include "cdds/sim/simulation.hpp"

#include <box2d/b2_distance.h>
#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cdds/core/error.hpp"
#include "lidar.hpp"

namespace cdds::sim {

namespace {

constexpr uint16 kChairCategory = 0x0001;
constexpr uint16 kObstacleCategory = 0x0002;
constexpr int kVelocityIterations = 4;
constexpr int kPositionIterations = 2;
constexpr int kStartDraws = 1000;
constexpr double kStartMargin = 0.02;  // m, min free gap around a drawn start footprint
constexpr uint64_t kFaultStream = 0xfa017;  // the faults' random stream, derived from the seed
constexpr uint64_t kPeopleStream = 0x9e091e;  // the people's random stream

}  // namespace

double motor_update(const ChairSpec& c, double speed, double reference, double dt) {
  reference = std::clamp(reference, -c.wheel_speed_max, c.wheel_speed_max);
  const double gain = c.motor_tau > 0 ? 1.0 - std::exp(-dt / c.motor_tau) : 1.0;
  const double step_max = c.accel_max * dt;
  const double change = std::clamp((reference - speed) * gain, -step_max, step_max);
  return std::clamp(speed + change, -c.wheel_speed_max, c.wheel_speed_max);
}

namespace {

// Distance between two convex polygons given in world coordinates (0 if they overlap).
double polygon_distance(const b2Vec2* a, int na, const b2Vec2* b, int nb) {
  b2DistanceInput in;
  in.proxyA.Set(a, na, 0.f);
  in.proxyB.Set(b, nb, 0.f);
  in.transformA.SetIdentity();
  in.transformB.SetIdentity();
  in.useRadii = false;
  b2SimplexCache cache;
  cache.count = 0;
  b2DistanceOutput out;
  b2Distance(&out, &cache, &in);
  return out.distance;
}

// A lower bound of the distance between two boxes from their bounding boxes.
double aabb_gap(const b2Vec2& alo, const b2Vec2& ahi, const b2Vec2& blo, const b2Vec2& bhi) {
  const double dx = std::max({0.f, blo.x - ahi.x, alo.x - bhi.x});
  const double dy = std::max({0.f, blo.y - ahi.y, alo.y - bhi.y});
  return std::hypot(dx, dy);
}

Rect footprint_rect(const ChairSpec& c, const Pose& p) {
  return {{p.x, p.y}, c.length / 2, c.width / 2, p.theta};
}

}  // namespace

// Flags a collision when a contact between the chair and anything else begins (Box2D calls
// BeginContact inside Step when two fixtures start touching).
class Simulation::ContactListener : public b2ContactListener {
 public:
  explicit ContactListener(bool* flag) : flag_(flag) {}
  void BeginContact(b2Contact* contact) override {
    const uint16 a = contact->GetFixtureA()->GetFilterData().categoryBits;
    const uint16 b = contact->GetFixtureB()->GetFilterData().categoryBits;
    if ((a | b) & kChairCategory) *flag_ = true;
  }

 private:
  bool* flag_;
};

Simulation::Simulation(std::shared_ptr<const WorldSpec> world,
                       std::shared_ptr<const ChairSpec> chair,
                       std::shared_ptr<const LidarSpec> lidar,
                       std::shared_ptr<const FaultSpec> faults)
    : world_spec_(std::move(world)),
      chair_spec_(std::move(chair)),
      lidar_spec_(std::move(lidar)),
      faults_(faults ? std::move(faults) : std::make_shared<const FaultSpec>()) {
  const std::vector<char>& glass = world_spec_->obstacle_glass;
  for (size_t i = 0; i < world_spec_->obstacles.size(); ++i)
    static_polys_.emplace_back(world_spec_->obstacles[i], i < glass.size() && glass[i]);
  polys_ = static_polys_;
  // Before the first reset every door is at its narrowest.
  for (const auto& d : world_spec_->doors) door_widths_.push_back(d.width);
  for (const auto& r : world_spec_->narrowest_door_pieces) polys_.emplace_back(r);
  scan_.assign(lidar_spec_->beams, static_cast<float>(lidar_spec_->range_max));
  listener_ = std::make_unique<ContactListener>(&collided_);
  scanner_ = std::make_unique<detail::LidarScanner>(*lidar_spec_, faults_->lidar);
  crowd_ = std::make_unique<Crowd>(std::shared_ptr<const PeopleSpec>(world_spec_, &world_spec_->people));
  const LidarFaults& lf = faults_->lidar;
  lidar_faults_ = lf.dropout > 0 || lf.burst_share > 0 || lf.spurious > 0 || lf.latency > 0 ||
                  lf.scan_drop > 0;
  if (lidar_faults_) {
    history_.assign(static_cast<size_t>(lf.latency) + 1, scan_);
    measured_scan_ = scan_;
  }
  if (world_spec_->start.fixed && footprint_clearance(world_spec_->start.pose) <= 0)
    throw InputError(world_spec_->start_origin +
                     ": the chair's footprint at the start pose overlaps a wall or box");
}

Simulation::~Simulation() = default;

double Simulation::beam_angle(int i) const { return scanner_->beam_angle(i); }

std::vector<float> Simulation::reference_scan() const {
  std::vector<float> out(lidar_spec_->beams);
  scanner_->scan_world(*b2world_, chair_body_->GetTransform(), kChairCategory, circles_,
                       out.data());
  return out;
}

Pose Simulation::pose() const {
  const b2Vec2 p = chair_body_->GetPosition();
  return {p.x, p.y, chair_body_->GetAngle()};
}

std::array<Vec2, 4> Simulation::footprint() const { return footprint_rect(*chair_spec_, pose()).corners(); }

double Simulation::footprint_clearance(const Pose& pose) const {
  const detail::ObstaclePoly fp(footprint_rect(*chair_spec_, pose));
  double best = std::numeric_limits<double>::infinity();
  for (const auto& o : polys_) {
    if (aabb_gap(fp.lo, fp.hi, o.lo, o.hi) >= best) continue;
    best = std::min(best, polygon_distance(fp.v, 4, o.v, 4));
  }
  return best;
}

double Simulation::nearest_obstacle_distance() const { return footprint_clearance(pose()); }

double Simulation::nearest_person_distance() const {
  return crowd_->distance_to(footprint_rect(*chair_spec_, pose()));
}

ChairMotion Simulation::chair_motion() const {
  const Pose p = pose();
  const b2Vec2 v = chair_body_->GetLinearVelocity();
  return {footprint_rect(*chair_spec_, p), {p.x, p.y}, {v.x, v.y}, chair_body_->GetAngularVelocity()};
}

Pose Simulation::draw_start() {
  const StartSpec& s = world_spec_->start;
  for (int k = 0; k < kStartDraws; ++k) {
    Pose p{rng_.uniform(s.region_lo.x, s.region_hi.x), rng_.uniform(s.region_lo.y, s.region_hi.y),
           rng_.uniform(s.heading_lo, s.heading_hi)};
    if (footprint_clearance(p) > kStartMargin) return p;
  }
  throw InputError(world_spec_->start_origin + ": no collision-free start pose found in the region");
}

void Simulation::place_random_doors() {
  door_rects_.clear();
  door_widths_.clear();
  for (const auto& d : world_spec_->doors) {
    const double w = d.random_width() ? rng_.uniform(d.width, d.width_max) : d.width;
    door_widths_.push_back(w);
    if (!d.random_width()) continue;
    for (const Rect& r : door_pieces(d, w)) {
      door_rects_.push_back(r);
      polys_.emplace_back(r, d.glass);
    }
  }
}

void Simulation::place_random_boxes(const Pose& start) {
  const RandomBoxesSpec& s = world_spec_->random_boxes;
  boxes_.clear();
  if (!s.enabled()) return;
  const int count = s.count_min + static_cast<int>(rng_.below(s.count_max - s.count_min + 1));
  const detail::ObstaclePoly fp(footprint_rect(*chair_spec_, start));
  const auto& route = world_spec_->route;
  for (int b = 0; b < count; ++b) {
    for (int attempt = 0; attempt < s.max_attempts; ++attempt) {
      Rect r;
      r.half_w = rng_.uniform(s.size_min, s.size_max) / 2;
      r.half_h = rng_.uniform(s.size_min, s.size_max) / 2;
      r.angle = s.angle_max > s.angle_min ? rng_.uniform(s.angle_min, s.angle_max) : s.angle_min;
      r.center = {rng_.uniform(s.region_lo.x, s.region_hi.x),
                  rng_.uniform(s.region_lo.y, s.region_hi.y)};
      const detail::ObstaclePoly p(r);
      bool ok = polygon_distance(p.v, 4, fp.v, 4) >= s.clearance_start;
      for (size_t i = 0; ok && i < polys_.size(); ++i)
        ok = aabb_gap(p.lo, p.hi, polys_[i].lo, polys_[i].hi) > s.spacing ||
             polygon_distance(p.v, 4, polys_[i].v, 4) > s.spacing;
      for (size_t i = 0; ok && i < route.size(); ++i) {
        b2Vec2 seg[2];
        seg[0].Set(route[i].x, route[i].y);
        const Vec2& nxt = route[std::min(i + 1, route.size() - 1)];
        seg[1].Set(nxt.x, nxt.y);
        ok = polygon_distance(p.v, 4, seg, i + 1 < route.size() ? 2 : 1) >= s.clearance_route;
      }
      if (!ok) continue;
      boxes_.push_back(r);
      polys_.push_back(p);
      break;
    }
  }
}

void Simulation::build_world(const Pose& start) {
  b2world_ = std::make_unique<b2World>(b2Vec2(0.f, 0.f));
  b2world_->SetContactListener(listener_.get());
  b2world_->SetAllowSleeping(false);

  b2BodyDef sdef;
  b2Body* ground = b2world_->CreateBody(&sdef);
  auto add_rect = [&](const Rect& r) -> b2Fixture* {
    b2PolygonShape shape;
    shape.SetAsBox(r.half_w, r.half_h, b2Vec2(r.center.x, r.center.y), r.angle);
    shape.m_radius = 0.f;  // contact at true touch, not 2 cm before (Box2D's polygon skin)
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.friction = 0.f;
    fd.filter.categoryBits = kObstacleCategory;
    fd.filter.maskBits = kChairCategory;
    return ground->CreateFixture(&fd);
  };
  // polys_ holds the static obstacles, the door pieces, then the random boxes, in this order.
  size_t k = 0;
  for (const auto& r : world_spec_->obstacles) polys_[k++].fixture = add_rect(r);
  for (const auto& r : door_rects_) polys_[k++].fixture = add_rect(r);
  for (const auto& r : boxes_) polys_[k++].fixture = add_rect(r);

  b2BodyDef cdef;
  cdef.type = b2_dynamicBody;
  cdef.position.Set(start.x, start.y);
  cdef.angle = start.theta;
  cdef.allowSleep = false;
  chair_body_ = b2world_->CreateBody(&cdef);
  b2PolygonShape shape;
  shape.SetAsBox(chair_spec_->length / 2, chair_spec_->width / 2);
  shape.m_radius = 0.f;
  b2FixtureDef fd;
  fd.shape = &shape;
  fd.density = chair_spec_->density;
  fd.friction = 0.f;
  fd.filter.categoryBits = kChairCategory;
  fd.filter.maskBits = kObstacleCategory;
  chair_body_->CreateFixture(&fd);
}

void Simulation::reset(uint64_t seed) { do_reset(seed, nullptr); }
void Simulation::reset(uint64_t seed, const Pose& start) { do_reset(seed, &start); }

void Simulation::do_reset(uint64_t seed, const Pose* given) {
  rng_.seed_with(seed);
  fault_rng_.seed_with(derive_seed(seed, kFaultStream));
  polys_ = static_polys_;
  boxes_.clear();
  place_random_doors();
  Pose start = given ? *given : world_spec_->start.fixed ? world_spec_->start.pose : draw_start();
  place_random_boxes(start);
  if (faults_->lidar.glass_boxes > 0) {
    // The world's boxes (the last of the static obstacles) and the random boxes (the last of
    // polys_), each glass this run with probability glass_boxes.
    const size_t static_boxes = world_spec_->boxes.size();
    for (size_t i = static_polys_.size() - static_boxes; i < static_polys_.size(); ++i)
      if (fault_rng_.uniform() < faults_->lidar.glass_boxes) polys_[i].glass = true;
    for (size_t i = polys_.size() - boxes_.size(); i < polys_.size(); ++i)
      if (fault_rng_.uniform() < faults_->lidar.glass_boxes) polys_[i].glass = true;
  }
  build_world(start);
  w_left_ = w_right_ = 0;
  commands_ = {};
  v_ = omega_ = 0;
  time_ = 0;
  collided_ = footprint_clearance(start) <= 0;
  hit_person_ = false;
  if (world_spec_->people.any()) {
    crowd_obstacles_ = world_spec_->obstacles;
    crowd_obstacles_.insert(crowd_obstacles_.end(), door_rects_.begin(), door_rects_.end());
    crowd_obstacles_.insert(crowd_obstacles_.end(), boxes_.begin(), boxes_.end());
    crowd_->reset(derive_seed(seed, kPeopleStream), crowd_obstacles_, chair_motion());
  }
  history_count_ = 0;
  measured_age_ = 0;
  take_scan();
  measure();
}

void Simulation::step(double v_ref, double omega_ref) {
  const ChairSpec& c = *chair_spec_;
  v_ref = std::clamp(v_ref, -c.v_reverse, c.v_max);
  omega_ref = std::clamp(omega_ref, -c.omega_max, c.omega_max);
  // Eqs. 1-2 inverted: w_R - w_L = 2 d Omega / R, w_R + w_L = 2 V / R.
  commands_.right = std::clamp((v_ref + omega_ref * c.d) / c.wheel_radius, -c.wheel_speed_max,
                               c.wheel_speed_max);
  commands_.left = std::clamp((v_ref - omega_ref * c.d) / c.wheel_radius, -c.wheel_speed_max,
                              c.wheel_speed_max);
  collided_ = false;
  hit_person_ = false;
  const double dt = c.control_period / c.substeps;
  double heading_c = 1, heading_s = 0;  // heading the last sub-step's velocity was set along
  for (int k = 0; k < c.substeps; ++k) {
    w_left_ = motor_update(c, w_left_, commands_.left, dt);
    w_right_ = motor_update(c, w_right_, commands_.right, dt);
    const double vo = (w_right_ + w_left_) * c.wheel_radius / 2;             // Eq. 2
    const double wo = (w_right_ - w_left_) * c.wheel_radius / (2 * c.d);     // Eq. 1
    const double th = chair_body_->GetAngle();
    heading_c = std::cos(th);
    heading_s = std::sin(th);
    chair_body_->SetLinearVelocity(b2Vec2(vo * heading_c, vo * heading_s));
    chair_body_->SetAngularVelocity(wo);
    b2world_->Step(dt, kVelocityIterations, kPositionIterations);
    if (!crowd_->empty() && crowd_->step(time_ + k * dt, dt, chair_motion()))
      collided_ = hit_person_ = true;
  }
  time_ += c.control_period;
  // Measured speeds: Box2D's velocities after the last sub-step (changed only by contacts), the
  // forward speed along the heading it was commanded in.
  const b2Vec2 vel = chair_body_->GetLinearVelocity();
  v_ = vel.x * heading_c + vel.y * heading_s;
  omega_ = chair_body_->GetAngularVelocity();
  take_scan();
  measure();
}

void Simulation::take_scan() {
  crowd_->visible_circles(circles_);
  scanner_->scan(chair_body_->GetTransform(), polys_, circles_, scan_.data());
  scanner_->add_noise(rng_, scan_.data());
}

void Simulation::measure() {
  const OdometryFaults& o = faults_->odometry;
  measured_v_ = v_;
  measured_omega_ = omega_;
  if (o.any()) {
    const double slip = o.slip > 0 && fault_rng_.uniform() < o.slip ? 1 + o.slip_error : 1.0;
    measured_v_ = slip * (1 + o.scale_v) * v_ + o.bias_v;
    measured_omega_ = slip * (1 + o.scale_omega) * omega_ + o.bias_omega;
  }
  if (!lidar_faults_) return;
  const LidarFaults& l = faults_->lidar;
  // This scan, faulted, joins the ring; the controller gets the one `latency` periods old (the
  // oldest there is early in a run), unless this period's scan is lost.
  const int depth = static_cast<int>(history_.size());
  const bool first = history_count_ == 0;  // the run's first scan: never lost
  history_head_ = history_count_ == 0 ? 0 : (history_head_ + 1) % depth;
  std::vector<float>& slot = history_[static_cast<size_t>(history_head_)];
  slot = scan_;
  scanner_->add_faults(fault_rng_, slot.data());
  history_count_ = std::min(history_count_ + 1, depth);
  const bool lost = l.scan_drop > 0 && fault_rng_.uniform() < l.scan_drop;
  if (lost && !first) {  // the previous measured scan stands, a period older
    ++measured_age_;
    return;
  }
  const int age = std::min(l.latency, history_count_ - 1);
  measured_scan_ = history_[static_cast<size_t>((history_head_ - age + depth) % depth)];
  measured_age_ = age;
}

std::vector<std::vector<std::array<double, 2>>> Simulation::obstacle_polygons() const {
  std::vector<std::vector<std::array<double, 2>>> out;
  auto add = [&](const Rect& r) {
    std::vector<std::array<double, 2>> poly;
    for (const auto& c : r.corners()) poly.push_back({c.x, c.y});
    out.push_back(std::move(poly));
  };
  for (const auto& r : world_spec_->obstacles) add(r);
  for (const auto& r : door_rects_) add(r);
  for (const auto& r : boxes_) add(r);
  return out;
}

}  // namespace cdds::sim
