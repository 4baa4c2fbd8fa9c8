// The per-episode simulation: a Box2D world built from a WorldSpec at every reset, the wheelchair
// as a dynamic body driven by the differential-drive kinematics (paper Eqs. 1-2) behind a motor
// model, a contact listener for collisions and a ray-cast LiDAR. It knows nothing of rewards or
// observations (see cdds/env/). Specs are shared and never mutated; everything that changes during
// an episode lives here, and step() allocates nothing.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "cdds/core/rng.hpp"
#include "cdds/sim/chair_spec.hpp"
#include "cdds/sim/crowd.hpp"
#include "cdds/sim/faults.hpp"
#include "cdds/sim/geometry.hpp"
#include "cdds/sim/world_spec.hpp"

class b2World;
class b2Body;

namespace cdds::sim {

namespace detail {
struct ObstaclePoly;
class LidarScanner;
}  // namespace detail

// Wheel speed references sent to the motors (rad/s), after the wheel speed limit.
struct WheelCommands {
  double left = 0;   // rad/s
  double right = 0;  // rad/s
};

// The motor model of one wheel (see ChairSpec): returns the wheel speed after `dt` seconds of
// tracking `reference` from `speed`.
double motor_update(const ChairSpec& chair, double speed, double reference, double dt);

class Simulation {
 public:
  // Throws InputError (naming the world's start) if a fixed start pose puts the chair's footprint
  // into an obstacle.
  // `faults` (none: no fault) are the sensors' (cdds/sim/faults.hpp).
  Simulation(std::shared_ptr<const WorldSpec> world, std::shared_ptr<const ChairSpec> chair,
             std::shared_ptr<const LidarSpec> lidar,
             std::shared_ptr<const FaultSpec> faults = nullptr);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // New episode: a fresh b2World, the start pose (fixed, or drawn from the start region), the
  // random boxes re-placed, wheels at rest, a first scan. Every draw comes from `seed`.
  void reset(uint64_t seed);
  // The same with the start pose given (random boxes keep their clearance from it).
  void reset(uint64_t seed, const Pose& start);
  // One control period: V_ref (m/s, clipped to [0, v_max]) and Omega_ref (rad/s, clipped to
  // [-omega_max, omega_max]) -> wheel references (Eqs. 1-2 inverted) -> `substeps` physics
  // sub-steps of motor model + Box2D, then one scan.
  void step(double v_ref, double omega_ref);

  // Ranges (m) of the last reset/step, beam 0 on the right; clipped to [range_min, range_max].
  // With glass (world file or faults) or an incidence cutoff, what the LiDAR returns of the world
  // now; the per-beam faults, latency and lost scans are in measured_scan() only.
  const std::vector<float>& scan() const { return scan_; }
  // The scan a controller gets: scan() with the LiDAR's dropouts, bursts and dust, `latency`
  // control periods old (the first scan of a run until there is an older one), and the
  // previous one again when this one is lost. scan() itself without LidarFaults.
  const std::vector<float>& measured_scan() const {
    return lidar_faults_ ? measured_scan_ : scan_;
  }
  // How old measured_scan() is by its stamp (s): `latency` periods, one more for every lost
  // scan since, 0 without LidarFaults; 0 with lidar.stamp: arrival (every scan looks new).
  double measured_scan_stamp_age() const {
    return faults_->lidar.stamp_on_arrival ? 0.0 : measured_age_ * chair_spec_->control_period;
  }
  // The speeds odometry reports (OdometryFaults); v() and omega() without odometry faults.
  double measured_v() const { return measured_v_; }          // m/s
  double measured_omega() const { return measured_omega_; }  // rad/s
  const FaultSpec& faults() const { return *faults_; }
  // Chair-frame angle (rad) of beam i: -fov/2 + (i + 0.5) fov / beams.
  double beam_angle(int i) const;
  // The noise-free scan at the current pose computed beam by beam with b2World::RayCast (the
  // reference the fast scan is tested against; see src/sim/lidar.hpp).
  std::vector<float> reference_scan() const;
  Pose pose() const;
  double v() const { return v_; }          // m/s, measured forward speed of O
  double omega() const { return omega_; }  // rad/s, measured rotational speed
  // True if a contact between the chair and an obstacle began during the last step (or reset),
  // or the chair caused a contact with a person (cdds/sim/crowd.hpp).
  bool collided() const { return collided_; }
  // True if the last step's collision was a chair-caused contact with a person.
  bool hit_person() const { return hit_person_; }
  // The people of this episode (empty in a world without people).
  const Crowd& crowd() const { return *crowd_; }
  // m, distance from the chair's footprint to the nearest person's body (+inf without people).
  double nearest_person_distance() const;
  // m, exact distance from the chair's footprint to the nearest obstacle (0 when touching).
  double nearest_obstacle_distance() const;
  // What the motors were commanded in the last step.
  WheelCommands wheel_commands() const { return commands_; }
  // The wheel speeds now (rad/s), after the motor model.
  WheelCommands wheel_speeds() const { return {w_left_, w_right_}; }
  double time() const { return time_; }  // s since reset
  // This episode's random boxes (the static obstacles are world().obstacles).
  const std::vector<Rect>& random_boxes() const { return boxes_; }
  // This episode's width of every door (m, in world().doors order): drawn at reset for a door of
  // random width, the written width otherwise.
  const std::vector<double>& door_widths() const { return door_widths_; }
  // World geometry of this episode (walls, door pieces, boxes, random boxes) as polygons
  // (corners in m, CCW), for drawing.
  std::vector<std::vector<std::array<double, 2>>> obstacle_polygons() const;
  // The chair's footprint corners (m, world frame, CCW) at the current pose.
  std::array<Vec2, 4> footprint() const;

  const WorldSpec& world() const { return *world_spec_; }
  const ChairSpec& chair() const { return *chair_spec_; }
  const LidarSpec& lidar() const { return *lidar_spec_; }

  // Distance (m) from the footprint at `pose` to the nearest static obstacle or current random
  // box (0 if overlapping); works before the first reset (static obstacles only).
  double footprint_clearance(const Pose& pose) const;

 private:
  class ContactListener;

  void build_world(const Pose& start);
  void place_random_doors();
  void place_random_boxes(const Pose& start);
  Pose draw_start();
  void do_reset(uint64_t seed, const Pose* start);
  void take_scan();
  // The chair as the crowd sees it now.
  ChairMotion chair_motion() const;
  // The measured scan and speeds of this reset/step (faults).
  void measure();

  std::shared_ptr<const WorldSpec> world_spec_;
  std::shared_ptr<const ChairSpec> chair_spec_;
  std::shared_ptr<const LidarSpec> lidar_spec_;
  std::shared_ptr<const FaultSpec> faults_;
  bool lidar_faults_ = false;  // any LidarFaults beyond glass and incidence (measured_scan_)

  std::vector<detail::ObstaclePoly> static_polys_;  // static obstacles (fixed for the world)
  std::vector<detail::ObstaclePoly> polys_;  // static, door pieces, random boxes; fixtures
  std::vector<Rect> door_rects_;             // pieces of this episode's doors of random width
  std::vector<double> door_widths_;          // m, every door's width this episode
  std::vector<Rect> boxes_;                  // random boxes of this episode

  std::unique_ptr<b2World> b2world_;
  b2Body* chair_body_ = nullptr;
  std::unique_ptr<ContactListener> listener_;
  std::unique_ptr<detail::LidarScanner> scanner_;
  std::unique_ptr<Crowd> crowd_;
  std::vector<Circle> circles_;  // what the LiDAR sees of the people now
  std::vector<Rect> crowd_obstacles_;  // reset scratch: this episode's obstacles
  Rng rng_;

  std::vector<float> scan_;
  Rng fault_rng_;                            // the faults' draws (rng_'s stream stays as without)
  std::vector<std::vector<float>> history_;  // the last latency + 1 faulted scans (a ring)
  int history_head_ = 0, history_count_ = 0;
  std::vector<float> measured_scan_;
  int measured_age_ = 0;  // control periods: how old measured_scan_ is
  double measured_v_ = 0, measured_omega_ = 0;
  double w_left_ = 0, w_right_ = 0;  // rad/s, wheel speeds
  WheelCommands commands_;
  double v_ = 0, omega_ = 0;
  double time_ = 0;
  bool collided_ = false;
  bool hit_person_ = false;
};

}  // namespace cdds::sim
