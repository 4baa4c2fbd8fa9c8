// Runs an exported actor: (21 LiDAR bins or a raw scan, user command, current speeds) ->
// (V_ref, Omega_ref). Everything is allocated at construction; act_bins and act_scan allocate
// nothing, so they can run in a control loop. One Policy per thread (it holds scratch buffers and
// the output filter's state); Policies built from the same file are independent.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdds/deploy/actor_model.hpp"
#include "cdds/deploy/footprint_guard.hpp"
#include "cdds/deploy/observation.hpp"

namespace cdds::deploy {

struct Command {
  double v_ref = 0;      // forward speed reference (m/s), in [0, v_max]
  double omega_ref = 0;  // rotational speed reference (rad/s), in [-omega_max, omega_max]
};

// Speeds (m/s, rad/s) beyond this in magnitude are no reading of a wheelchair nor a joystick:
// a sensor or caller fault (act_bins, act_scan).
inline constexpr double kMaxInputSpeed = 100.0;

class Policy {
 public:
  // Validates the model (InputError naming "actor" as the source on a bad model).
  explicit Policy(ActorModel model);
  // load_actor(path, options), then the Policy.
  static Policy load(const std::string& path, const LoadOptions& options = {});

  // `bins`: lidar_bins minima (m); speeds in m/s and rad/s. Applies the output filter and the
  // authority arbitration of the model's meta (observation.hpp). InputError if the model has a
  // footprint guard, which needs the raw scan (act_scan).
  Command act_bins(const float* bins, double v_user, double omega_user, double v_chair,
                   double omega_chair);
  // `ranges`: a raw scan of n = lidar_beams ranges (m), beam 0 on the right. InputError if n
  // differs from meta().lidar_beams. After the filter and the arbitration, applies the footprint
  // guard of the meta if it has one (footprint_guard.hpp).
  // Both fail closed on speeds they cannot act on: with any of the four non-finite or beyond
  // kMaxInputSpeed in magnitude, the command is a stop, (0, 0), and the call changes no state
  // (filter, history, guard), as if it had not been made.
  Command act_scan(const float* ranges, int n, double v_user, double omega_user, double v_chair,
                   double omega_chair);
  // Forgets the output filter's state, the observation history and the guard's memory (a new
  // run).
  void reset() {
    has_previous_ = false;
    history_.clear();
    guard_.clear();
  }
  // The age (s) of the scans the next act_scan calls get (now minus the scan's stamp), for the
  // guard to place their returns where the chair was (FootprintGuard::set_scan_age); a
  // negative age goes back to the file's guard_scan_latency.
  void set_scan_age(double seconds) { guard_.set_scan_age(seconds); }
  // Whether the guard changed the last act_scan's command.
  bool guarded() const { return guarded_; }
  // The chair was sent (0, 0) instead of the last act_scan's command (a supervisor held it):
  // the guard's odometry takes the stop as the command followed.
  void stopped() { guard_.sent(0.0, 0.0); }
  // The footprint guard (off unless meta().guard.horizon > 0), for drawing what it remembers.
  const FootprintGuard& guard() const { return guard_; }

  // The raw actor output (2 entries, before the action mapping) of the last act_bins or
  // act_scan that ran the actor (a call refused for its speeds does not); zeros before any.
  const Eigen::VectorXf& last_actor_output() const { return hidden_.back(); }

  // The raw actor output in [-1, 1]^2 for an observation of obs_dim() entries (see
  // observation.hpp); for tests against the training-side actor. Allocates its result.
  Eigen::VectorXf actor_output(const Eigen::VectorXf& obs) const;

  // The observation the last act_bins or act_scan fed the actor (obs_dim() entries, zeros
  // before the first; a call that failed closed leaves it as it was).
  const Eigen::VectorXf& observation() const { return obs_; }

  const PolicyMeta& meta() const { return model_.meta; }
  const ActorModel& model() const { return model_; }
  int obs_dim() const { return static_cast<int>(obs_.size()); }

 private:
  enum class Activation { kRelu, kTanh, kSigmoid, kLinear };

  // Applies an activation in place.
  static void activate(Activation a, Eigen::VectorXf& h);
  // Runs the layers on obs_ into the scratch buffers; returns the output layer's buffer.
  const Eigen::VectorXf& forward();
  Command finish(const float* bins, double v_user, double omega_user, double v_chair,
                 double omega_chair);

  ActorModel model_;
  std::vector<Activation> activations_;  // per layer
  Eigen::VectorXf obs_;                  // observation scratch (obs_dim)
  BinHistory history_;                   // the normalised bins of the last steps
  FootprintGuard guard_;                 // off unless meta.guard.horizon > 0
  bool guarded_ = false;                 // the guard changed the last command
  std::vector<Eigen::VectorXf> hidden_;  // per layer output scratch (out_i)
  std::vector<float> bins_;              // binned scan scratch (lidar_bins, m)
  bool has_previous_ = false;            // output filter initialised
  Command previous_;                     // last filtered actor command (before arbitration)
};

}  // namespace cdds::deploy
