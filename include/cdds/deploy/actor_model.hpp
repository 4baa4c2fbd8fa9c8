// The exported actor: the weights of the actor network plus everything a deployer needs to feed
// it and use its output without cdds's training code (docs/formats.md, "actor.h5").
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "cdds/core/error.hpp"
#include "cdds/deploy/footprint_guard.hpp"
#include "cdds/deploy/observation.hpp"

namespace cdds::deploy {

// Value of the root attribute `format` and the version this library reads and writes.
inline constexpr const char* kActorFormat = "cdds-actor";
inline constexpr int kActorFormatVersion = 1;
// No weight or bias of an actor may exceed this in magnitude: trained actors stay below 10
// (the shipped one below 7.2); anything larger is a corrupt or edited file.
inline constexpr float kMaxAbsWeight = 1e4f;
// The action mappings of cdds/deploy/observation.hpp, stored as meta/action_mapping: the paper's
// Eq. 4 (ActionMode::kAbsolute) and the residual one (ActionMode::kResidual).
inline constexpr const char* kActionMapping =
    "v_ref=v_max*(clip(a1)+1)/2,omega_ref=omega_max*clip(a2)";
inline constexpr const char* kResidualActionMapping =
    "v_ref=clip(v_user+v_max*clip(a1),0,v_max),"
    "omega_ref=clip(omega_user+2*omega_max*clip(a2),-omega_max,omega_max)";
// The meta/action_mapping string of a mode.
inline const char* action_mapping_text(ActionMode mode) {
  return mode == ActionMode::kResidual ? kResidualActionMapping : kActionMapping;
}

// How the actor's inputs are built and its outputs used. Immutable once exported.
struct PolicyMeta {
  std::string obs_layout;          // observation_layout(lidar_bins); default "" = derived on save
  int lidar_beams = 360;           // beams of a raw scan; default 360
  double lidar_fov = 3.14159265358979323846;  // field of view (rad), centred ahead; default pi
  double lidar_range_min = 0.05;   // ranges are clipped below (m); default 0.05
  double lidar_range_max = 6.0;    // ranges are clipped above and normalised by it (m); default 6
  int lidar_bins = 21;             // bins (minima over beam groups) fed to the actor; default 21
  // Lags (control steps) of the lagged bins after the speeds (observation.hpp); strictly
  // increasing, in [1, kMaxHistoryLag]; meta/obs_history, absent = none (default).
  std::vector<int> obs_history;
  double v_max = 1.0;              // forward speed limit of Eq. 4 (m/s); default 1
  double omega_max = 1.0;          // rotational speed limit of Eq. 4 (rad/s); default 1
  double control_period = 0.1;     // period the actor was trained to act at (s); default 0.1
  ActionMode action_mode = ActionMode::kAbsolute;  // meta/action_mapping; default Eq. 4
  // Output low-pass filter: y_k = alpha * y_{k-1} + (1 - alpha) * x_k on (V_ref, Omega_ref),
  // in [0, 1); default 0 = off.
  double output_filter_alpha = 0.0;
  // The filter fades out linearly below this nearest LiDAR range (m): alpha * min(1, r / fade);
  // >= 0; default 0 = alpha at every range.
  double output_filter_fade_range = 0.0;
  // Authority arbitration (observation.hpp): the actor's share of the command falls from 1 at a
  // nearest LiDAR range of arbitration_full_range to 0 at arbitration_free_range (m), beyond
  // which the user's command passes through. 0 <= full < free; default free = 0 = off.
  double arbitration_full_range = 0.0;
  double arbitration_free_range = 0.0;
  // The footprint guard (footprint_guard.hpp), applied last: meta/guard_horizon (0 = off, the
  // default; files without it have none), meta/guard_margin, meta/guard_memory.
  GuardSpec guard;
  // The chair as the guard models it: meta/chair_length, chair_width, lidar_mount_x,
  // lidar_mount_y, wheel_radius, wheel_half_track, motor_tau, wheel_accel_max, wheel_speed_max
  // (absent = the defaults).
  ChairModel chair;
  std::string config_hash;         // hash of the resolved training config; default ""
  std::string git_revision;        // cdds revision that trained the actor; default ""
};

// An MLP actor: layer i computes act_i(W[i] * x + b[i]). W[i] is out x in.
struct ActorModel {
  std::vector<Eigen::MatrixXf> W;        // per layer, (out_i x in_i); in_0 = obs_dim(meta)
  std::vector<Eigen::VectorXf> b;        // per layer, (out_i); out of the last layer = 2
  std::vector<std::string> activations;  // per layer: "relu", "tanh", "sigmoid" or "linear"
  PolicyMeta meta;
  // The file's verified content checksum (root attribute content_sha256, docs/formats.md,
  // "Checksums") as load_actor found it; "" for a file written before checksums, or a model
  // not loaded from a file. save_actor writes a new one.
  std::string content_sha256;
  // The file's verified whole-file digest (its HDF5 user block, docs/formats.md, "File
  // digest"); "" for a file written before digests, or a model not loaded from a file.
  std::string file_sha256;
};

// How load_actor treats a file without a whole-file digest.
struct LoadOptions {
  // true: such a file is refused before HDF5 reads it (an InputError); false: it loads with one
  // warning line on stderr. cdds's `--require-digest` (io::require_file_digests) adds true.
  bool require_digest = false;
};

// Entries of the observation the actor takes: lidar_bins + 4 + lidar_bins per history lag.
inline int obs_dim(const PolicyMeta& m) {
  return observation_size(m.lidar_bins, m.obs_history.size());
}

// Layer sizes {in, hidden..., out} of a model (assumes consistent shapes).
std::vector<int> layer_sizes(const ActorModel& model);

// A model with the given layer sizes {in, hidden..., out}, zero weights and biases; callers fill
// the weights (the deployment library draws no random numbers). One activation per layer.
ActorModel make_zero_actor(const std::vector<int>& sizes,
                           const std::vector<std::string>& activations, const PolicyMeta& meta);

// Checks shapes (chained layers, input lidar_bins + 4, output 2), activations, finite weights
// within |w| <= kMaxAbsWeight and metadata ranges. InputError "<source>: <item>: <problem>" on the first problem.
void validate_actor(const ActorModel& model, const std::string& source);

// Writes `path` atomically (temporary file, then rename), with its checksums (cdds/io/
// h5_checksum.hpp). InputError if the model is invalid, RuntimeError if the file cannot be
// written. An empty meta.obs_layout is derived from the bins.
void save_actor(const std::string& path, const ActorModel& model);
// Reads, verifies and validates an actor.h5: first the whole-file digest, with plain reads (a
// file that does not match it is refused before HDF5 reads it), then through HDF5. InputError
// naming the file and the bad item (file digest, missing layer, shape mismatch, wrong format
// attribute, a dataset whose content does not match its checksum, unknown activation, bad
// metadata, corrupt file). A file without a digest or without checksums (written before them)
// loads with one warning line on stderr for each, unless options.require_digest.
ActorModel load_actor(const std::string& path, const LoadOptions& options = {});

}  // namespace cdds::deploy
