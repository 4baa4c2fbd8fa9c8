#include "cdds/control/policy_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "cdds/core/error.hpp"

namespace cdds::control {

PolicyController::PolicyController(deploy::Policy policy, std::string source,
                                   const SpeedLimits& limits)
    : policy_(std::move(policy)), source_(std::move(source)), limits_(limits) {
  // A guard that backs up (footprint_guard.hpp, step 6) commands reverse at its back-up speed.
  const deploy::GuardSpec& g = policy_.meta().guard;
  if (g.horizon > 0 && g.backup_after > 0) {
    limits_.v_reverse = std::max(limits_.v_reverse, g.backup_speed);
  }
}

PolicyController PolicyController::load(const std::string& path, const SpeedLimits& limits) {
  return PolicyController(deploy::Policy::load(path), path, limits);
}

void PolicyController::reset() {
  policy_.reset();
  if (recorder_) {
    deploy::RecordedCall call;
    call.kind = deploy::RecordKind::kReset;
    recorder_->write(call);
  }
}

ControlOutput PolicyController::act(const ControlInput& in) {
  if (in.scan == nullptr) throw RuntimeError("cdds: no scan in the control input");
  const deploy::PolicyMeta& m = policy_.meta();
  const int n = static_cast<int>(in.scan->size());
  if (n != m.lidar_beams || in.lidar.beams != m.lidar_beams ||
      std::abs(in.lidar.fov - m.lidar_fov) > 1e-6) {
    std::ostringstream s;
    s << source_ << ": the policy was trained on a LiDAR of " << m.lidar_beams << " beams over "
      << m.lidar_fov << " rad, the scan has " << n << " beams over " << in.lidar.fov << " rad";
    throw InputError(s.str());
  }
  // The age the guard assumes now: the last one given, else the file's scan latency.
  const double assumed = scan_age_ >= 0 ? scan_age_ : m.guard.scan_latency * m.control_period;
  if (in.scan_age >= 0 && in.scan_age != assumed) {
    scan_age_ = in.scan_age;
    policy_.set_scan_age(scan_age_);
    if (recorder_) {
      deploy::RecordedCall call;
      call.kind = deploy::RecordKind::kScanAge;
      call.scan_age = scan_age_;
      recorder_->write(call);
    }
  }
  deploy::Command c;
  if (recorder_) {
    const deploy::RecordedCall call = deploy::record_step(policy_, in.scan->data(), n, in.v_user,
                                                          in.omega_user, in.v_chair,
                                                          in.omega_chair);
    recorder_->write(call);
    c = {call.v_ref, call.omega_ref};
  } else {
    c = policy_.act_scan(in.scan->data(), n, in.v_user, in.omega_user, in.v_chair,
                         in.omega_chair);
  }
  ControlOutput out = clip_to_limits({c.v_ref, c.omega_ref}, limits_);
  out.guarded = policy_.guarded();
  return out;
}

}  // namespace cdds::control
