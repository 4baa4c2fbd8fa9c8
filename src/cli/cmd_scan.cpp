// cdds scan --world W --pose X Y THETA: places the chair (default chair and LiDAR specs) at a pose
// and prints the beam ranges and the observation's LiDAR bins as CSV:
//   kind,index,angle_rad,range_m,normalised
// with one `beam` row per beam (chair-frame angle, range in m, range / range_max) and one `bin`
// row per sector (angle of the sector's centre, min range in m, the observation value). In a world
// with people, `--time T` lets them walk T s (the chair standing at the pose) before the scan,
// and a `person` row per person in the world then follows:
//   person,id,x_m,y_m,distance_m
// (their body centre and its distance from the chair's footprint).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "cdds/core/error.hpp"
#include "cdds/env/observation.hpp"
#include "cdds/env/wheelchair_env.hpp"
#include "cdds/sim/simulation.hpp"
#include "cdds/sim/social_force.hpp"
#include "commands.hpp"

namespace cdds::cli {

namespace {

struct ScanOptions {
  std::string world;
  std::vector<std::string> overrides;
  std::vector<double> pose;
  uint64_t seed = 0;
  bool noise = false;
  int bins = env::kLidarBins;
  double time = 0;  // s the people walk before the scan
};

void run(const ScanOptions& o) {
  if (!std::ifstream(o.world)) throw InputError("--world: cannot open \"" + o.world + "\"");
  env::WheelchairEnvConfig cfg = env::default_wheelchair_env(o.world, o.overrides);
  sim::LidarSpec lidar = *cfg.lidar;
  if (!o.noise) lidar.noise_sigma = 0;
  if (o.bins > lidar.beams) throw InputError("--bins: must not exceed the beam count");
  sim::Simulation s(cfg.worlds[0].spec, cfg.chair, std::make_shared<const sim::LidarSpec>(lidar));
  const sim::Pose pose{o.pose[0], o.pose[1], o.pose[2]};
  s.reset(o.seed, pose);
  if (s.collided())
    std::fprintf(stderr, "cdds scan: warning: the chair's footprint overlaps an obstacle\n");
  // The people walk with the chair held at the pose (Simulation::step at zero speed).
  const long steps = static_cast<long>(std::llround(o.time / cfg.chair->control_period));
  for (long k = 0; k < steps; ++k) s.step(0, 0);
  const auto& r = s.scan();
  const float rmax = static_cast<float>(lidar.range_max);
  std::printf("kind,index,angle_rad,range_m,normalised\n");
  for (int i = 0; i < lidar.beams; ++i)
    std::printf("beam,%d,%.6f,%.6f,%.6f\n", i, s.beam_angle(i), r[i], r[i] / rmax);
  std::vector<float> bins(o.bins);
  env::lidar_bins(r.data(), lidar.beams, o.bins, static_cast<float>(lidar.range_min), rmax,
                  bins.data());
  for (int g = 0; g < o.bins; ++g) {
    const double centre = -lidar.fov / 2 + (g + 0.5) * lidar.fov / o.bins;
    std::printf("bin,%d,%.6f,%.6f,%.6f\n", g, centre, bins[g] * rmax, bins[g]);
  }
  const sim::Pose now = s.pose();
  const sim::Rect footprint{{now.x, now.y}, s.chair().length / 2, s.chair().width / 2, now.theta};
  for (const sim::PersonState& p : s.crowd().people()) {
    if (!p.active) continue;
    bool inside = false;
    const sim::Vec2 q = sim::nearest_point(footprint, p.position, &inside);
    const double d = inside ? 0.0 : std::max(0.0, sim::norm(p.position - q) - p.radius);
    std::printf("person,%d,%.6f,%.6f,%.6f\n", p.id, p.position.x, p.position.y, d);
  }
}

}  // namespace

void register_scan(CLI::App& app) {
  auto o = std::make_shared<ScanOptions>();
  CLI::App* c = app.add_subcommand("scan", "Print the LiDAR beams and the 21 bins at a pose (CSV)");
  c->add_option("--world", o->world, "World file")->required();
  c->add_option("--pose", o->pose, "Chair pose X Y THETA (m, m, rad)")->required()->expected(3);
  c->add_option("--set", o->overrides, "World override key.path=value (repeatable)");
  c->add_option("--seed", o->seed, "Seed of the random boxes")->capture_default_str();
  c->add_option("--time", o->time, "Seconds the people walk before the scan (chair at the pose)")
      ->capture_default_str()->check(CLI::Range(0.0, 3600.0));
  c->add_flag("--noise", o->noise, "Add the LiDAR's range noise (off by default)");
  c->add_option("--bins", o->bins, "LiDAR sectors")->capture_default_str()
      ->check(CLI::PositiveNumber);
  c->callback([o] { run(*o); });
}

}  // namespace cdds::cli
