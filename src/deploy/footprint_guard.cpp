// The footprint guard (footprint_guard.hpp): its parts composed, per step. Each part holds one
// job and its own constants; this file only says in which order they run and what they share.
#include "cdds/deploy/footprint_guard.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cdds::deploy {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

FootprintGuard::FootprintGuard(const GuardSpec& spec, const ChairModel& chair,
                               const GuardContext& context)
    : spec_(spec),
      chair_(chair),
      ctx_(context),
      odom_(chair, context.control_period, spec.odometry_tolerance > 0),
      backup_(spec, chair.length, context.control_period, context.v_max) {
  if (!enabled()) return;  // off: nothing allocated
  // The farthest the prediction can take O: full speed for the horizon and the lag, then
  // braking at the acceleration limit.
  const double v = ctx_.v_max;
  const double reach = std::hypot(chair_.length / 2, chair_.width / 2) +
                       v * (spec_.horizon + chair_.motor_tau) +
                       v * v / (2 * chair_.wheel_accel_max * chair_.wheel_radius) + spec_.margin;
  returns_ = ScanReturns(chair_, ctx_);
  memory_ = PointMemory(chair_, ctx_, spec_.memory, spec_.odometry_tolerance > 0);
  near_ = Clearance(chair_, reach, spec_.margin, spec_.odometry_tolerance);
  path_ = PredictedPath(chair_, ctx_, spec_);
  if (spec_.seen_only) seen_ = SeenSpace(chair_);
}

void FootprintGuard::set_scan_age(double seconds) {
  scan_age_ = std::isfinite(seconds) && seconds >= 0
                  ? std::min(seconds, kMaxScanLatency * ctx_.control_period)
                  : -1.0;
}

void FootprintGuard::clear() {
  odom_.clear();
  memory_.clear();
  near_.clear();
  backup_.clear();
  backed_up_ = false;
  seen_.clear();
}

void FootprintGuard::observe(const float* ranges, double v_chair, double omega_chair) {
  if (!enabled()) return;
  const bool starting = !odom_.started();  // the run's first scan
  odom_.observe(v_chair, omega_chair);     // 1. where the chair is now
  const OdomPose& now = odom_.pose();
  const OdomPose scan = scan_pose();       // and where it was when the LiDAR took the scan
  returns_.read(ranges);                   // 2. this scan's returns
  returns_.place_near(now, scan);
  if (spec_.seen_only) mark_seen(starting, scan);  // 7. the space seen free
  memory_.update(returns_, ranges, now, scan, odom_.sensitivity());  // 2. the points remembered
  near_.gather(memory_, now, odom_.sensitivity());  // 3. those within reach, chair frame
}

OdomPose FootprintGuard::scan_pose() const {
  // scan_latency observe() calls ago, or set_scan_age()'s age, between two calls' poses.
  return odom_.pose_back(scan_age_ >= 0 ? scan_age_ / ctx_.control_period
                                        : static_cast<double>(spec_.scan_latency));
}

void FootprintGuard::mark_seen(bool starting, const OdomPose& scan) {
  // Where the footprint stands is free; at a run's start, so is start_free around it. Then
  // every beam up to its return.
  seen_.mark_footprint(odom_.pose(), starting ? spec_.start_free : 0.0);
  seen_.mark_rays(returns_, scan);
}

double FootprintGuard::predicted_clearance(double v, double omega, double floor) const {
  if (near_.empty()) return kInf;
  const int n = path_.predict(v, omega, odom_.v(), odom_.omega());
  return near_.along(path_, n, floor);
}

bool FootprintGuard::apply(double* v, double* omega, double v_user, double omega_user) {
  backup_.start(v_user);
  backed_up_ = backup_.due() && back_up(omega_user, v, omega);  // 6. a back-up under way
  const bool changed = backed_up_ || choose(v, omega);         // 5. else the nearest that passes
  backup_.count(odom_.v(), *v, backed_up_, odom_.driven());     // 6. held at rest: back up next
  odom_.commanded(*v, *omega);
  return changed;
}

bool FootprintGuard::back_up(double omega_user, double* v, double* omega) {
  if (!enabled() || near_.empty()) {  // nothing within reach: no trap to back out of
    backup_.stop();
    return false;
  }
  const double need = needed_clearance();
  const double steer = std::min(std::max(omega_user, -ctx_.omega_max), ctx_.omega_max);
  for (double w : {steer, 0.0}) {
    if (passes(-spec_.backup_speed, w, need, kInf)) {  // reversing: the whole edge is checked
      *v = -spec_.backup_speed;
      *omega = w;
      backup_.stepped();
      return true;
    }
  }
  backup_.stop();
  return false;
}

bool FootprintGuard::passes(double v, double omega, double need, double x_limit) const {
  const int n = path_.predict(v, omega, odom_.v(), odom_.omega());
  if (spec_.odometry_tolerance > 0 ? !near_.uncertain_passes(path_, n, need)
                                   : near_.along(path_, n, need) < need)
    return false;
  return !spec_.seen_only || seen_.path_known_free(odom_.pose(), path_, n, x_limit);
}

bool FootprintGuard::choose(double* v, double* omega) const {
  if (!enabled() || near_.empty()) return false;
  const double need = needed_clearance();
  // Ahead of the LiDAR is this scan's view: what is there and not a point is free.
  if (passes(*v, *omega, need, chair_.lidar_x)) return false;
  CommandCandidates candidates;
  const size_t n = command_candidates(*v, *omega, ctx_.v_max, ctx_.omega_max, &candidates);
  for (size_t i = 0; i < n; ++i) {
    if (passes(candidates[i].v, candidates[i].omega, need, chair_.lidar_x)) {
      *v = candidates[i].v;
      *omega = candidates[i].omega;
      return true;
    }
  }
  *v = 0;  // none keeps the clearance: the emergency stop
  *omega = 0;
  return true;
}

}  // namespace cdds::deploy
