// CDDS: the trained policy as a controller. It feeds the raw scan, the user's command and the
// measured speeds to an exported actor (cdds::deploy::Policy, which bins the scan into the
// actor's LiDAR groups and applies the paper's action mapping, Eq. 4) and clips the command to
// the controller's speed limits.
#pragma once

#include <memory>
#include <string>

#include "cdds/control/controller.hpp"
#include "cdds/deploy/policy.hpp"
#include "cdds/deploy/recording.hpp"

namespace cdds::control {

class PolicyController : public Controller {
 public:
  // `source` names the policy in error messages (its file, usually).
  PolicyController(deploy::Policy policy, std::string source, const SpeedLimits& limits = {});
  // Loads an exported actor.h5 (InputError naming the file if it is not a valid actor). HDF5 is
  // not thread-safe: in parallel code load the model once (deploy::load_actor) and build the
  // controllers from copies of it instead.
  static PolicyController load(const std::string& path, const SpeedLimits& limits = {});

  std::string name() const override { return "cdds"; }
  // Forgets the policy's output-filter state.
  void reset() override;
  // InputError if the scan does not match the LiDAR the policy was trained with (beam count or
  // field of view), since its bins would then mean other directions. A known scan age
  // (in.scan_age >= 0) goes to the guard first, as cdds_assist_node gives it the stamp's
  // (compensate_scan_age).
  ControlOutput act(const ControlInput& in) override;

  const deploy::Policy& policy() const { return policy_; }
  // From now on, writes every reset and act (the policy's inputs and outputs) to `recorder`
  // (cdds eval --record-inputs); nullptr stops. The caller closes it.
  void record_to(std::shared_ptr<deploy::RecordingWriter> recorder) {
    recorder_ = std::move(recorder);
  }

 private:
  deploy::Policy policy_;
  std::string source_;
  SpeedLimits limits_;
  std::shared_ptr<deploy::RecordingWriter> recorder_;  // null: no recording
  double scan_age_ = -1;  // s, the age last given to the policy; -1: none yet
};

}  // namespace cdds::control
