#include "cdds/eval/runner.hpp"

#include <omp.h>

#include <cctype>
#include <cmath>
#include <exception>
#include <utility>

#include "cdds/control/policy_controller.hpp"
#include "cdds/core/error.hpp"
#include "cdds/core/rng.hpp"

namespace cdds::eval {

namespace {

// The FNV-1a hash of a scenario name, as a number (io::hash_hex prints the same hash).
uint64_t name_hash(const std::string& name) {
  uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : name) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

control::LidarGeometry geometry_of(const sim::LidarSpec& l) {
  control::LidarGeometry g;
  g.beams = l.beams;
  g.fov = l.fov;
  g.range_min = l.range_min;
  g.range_max = l.range_max;
  return g;
}

}  // namespace

uint64_t run_seed(uint64_t base, const std::string& scenario, int run) {
  return derive_seed(derive_seed(base, name_hash(scenario)), static_cast<uint64_t>(run));
}

RunRecord run_episode(sim::Simulation& sim, control::Controller& controller, Driver& driver,
                      double time_limit, uint64_t seed) {
  sim.reset(derive_seed(seed, 0));
  driver.reset(derive_seed(seed, 1));
  controller.reset();

  RunRecord rec;
  rec.dt = sim.chair().control_period;
  rec.random_boxes = sim.random_boxes();
  rec.people = sim.world().people.any();
  const control::LidarGeometry geometry = geometry_of(sim.lidar());
  const sim::GoalSpec& goal = sim.world().goal;
  const long max_steps = static_cast<long>(std::ceil(time_limit / rec.dt - 1e-9));
  rec.steps.reserve(static_cast<size_t>(max_steps));
  rec.outcome = Outcome::kTimeout;

  for (long k = 0; k < max_steps; ++k) {
    const sim::Pose pose = sim.pose();
    StepRecord s;
    s.t = sim.time();
    s.x = pose.x;
    s.y = pose.y;
    s.theta = pose.theta;
    s.v = sim.v();
    s.omega = sim.omega();
    s.nearest = sim.nearest_obstacle_distance();
    if (rec.people) {
      s.nearest_person = sim.nearest_person_distance();
      for (const sim::PersonState& p : sim.crowd().people())
        if (p.active)
          rec.people_path.push_back({static_cast<float>(s.t), p.id,
                                     static_cast<float>(p.position.x),
                                     static_cast<float>(p.position.y)});
    }
    const UserCommand user = driver.command({pose.x, pose.y, pose.theta}, rec.dt);
    s.v_user = user.v;
    s.omega_user = user.omega;

    control::ControlInput in;
    in.scan = &sim.measured_scan();
    in.lidar = geometry;
    in.v_user = user.v;
    in.omega_user = user.omega;
    in.v_chair = sim.measured_v();
    in.omega_chair = sim.measured_omega();
    in.dt = rec.dt;
    in.scan_age = sim.measured_scan_stamp_age();
    const control::ControlOutput out = controller.act(in);
    s.v_ref = out.v_ref;
    s.omega_ref = out.omega_ref;
    s.guarded = out.guarded;

    sim.step(out.v_ref, out.omega_ref);
    const sim::WheelCommands wheels = sim.wheel_commands();
    s.wheel_left = wheels.left;
    s.wheel_right = wheels.right;
    rec.steps.push_back(s);

    const sim::Pose after = sim.pose();
    if (sim.collided()) {
      rec.outcome = Outcome::kCollision;
      rec.person_collision = sim.hit_person();
      rec.collision_x = after.x;
      rec.collision_y = after.y;
      break;
    }
    if (goal.contains({after.x, after.y})) {
      rec.outcome = Outcome::kGoal;
      break;
    }
  }
  rec.end_time = sim.time();
  if (rec.people) {
    rec.person_caused = sim.crowd().person_caused_contacts();
    rec.walking_lost = sim.crowd().walking_lost();
  }
  return rec;
}

std::string recording_path(const std::string& dir, const std::string& scenario,
                           const std::string& controller, int run) {
  auto clean = [](std::string s) {
    for (char& c : s)
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '.') c = '_';
    return s;
  };
  return dir + "/" + clean(scenario) + "-" + clean(controller) + "-" + std::to_string(run) +
         ".cddsrec";
}

std::vector<JobResult> run_evaluation(const std::vector<Scenario>& scenarios,
                                      const EvalOptions& options,
                                      const ControllerFactory& make) {
  if (options.runs < 1) throw InputError("--runs: must be at least 1");
  if (options.controllers.empty()) throw InputError("--controllers: no controller given");

  // Every world a job needs, built once and shared by the simulations.
  std::vector<std::shared_ptr<const sim::WorldSpec>> worlds;
  std::vector<Job> jobs;
  std::vector<size_t> job_world;
  for (size_t si = 0; si < scenarios.size(); ++si) {
    const Scenario& sc = scenarios[si];
    std::vector<std::pair<bool, double>> variants{{false, sc.nominal_width}};
    if (sc.door_sweep)
      for (const double w : options.widths) variants.push_back({true, w});
    for (const auto& [sweep, width] : variants) {
      worlds.push_back(sweep ? world_with_door_width(sc, width) : sc.world);
      for (size_t ci = 0; ci < options.controllers.size(); ++ci)
        for (int run = 0; run < options.runs; ++run) {
          jobs.push_back({si, ci, run, sweep, width});
          job_world.push_back(worlds.size() - 1);
        }
    }
  }
  auto chair = std::make_shared<const sim::ChairSpec>(options.chair);
  auto lidar = std::make_shared<const sim::LidarSpec>(options.lidar);
  auto faults = std::make_shared<const sim::FaultSpec>(options.faults.sensors);
  // Controllers are checked once up front, so that a bad name or policy fails before any run.
  for (const std::string& name : options.controllers) (void)make(name);

  std::vector<JobResult> results(jobs.size());
  std::exception_ptr failure;
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  const long n = static_cast<long>(jobs.size());
#pragma omp parallel for schedule(dynamic) num_threads(threads)
  for (long i = 0; i < n; ++i) {
    try {
      const Job& job = jobs[i];
      const Scenario& sc = scenarios[job.scenario];
      std::unique_ptr<control::Controller> controller;
#pragma omp critical(cdds_eval_make_controller)
      controller = make(options.controllers[job.controller]);
      sim::Simulation sim(worlds[job_world[i]], chair, lidar, faults);
      DriverConfig driver_config = sc.driver;
      driver_config.faults = options.faults.user;
      Driver driver(driver_config, [&] {
        std::vector<Point> route;
        for (const sim::Vec2& p : sc.world->route) route.push_back({p.x, p.y});
        return route;
      }());
      std::shared_ptr<deploy::RecordingWriter> recorder;
      auto* policy = dynamic_cast<control::PolicyController*>(controller.get());
      if (!options.record_dir.empty() && !job.sweep && policy != nullptr) {
        recorder = std::make_shared<deploy::RecordingWriter>(
            recording_path(options.record_dir, sc.name, options.controllers[job.controller],
                           job.run),
            options.lidar.beams);
        policy->record_to(recorder);
      }
      JobResult& r = results[i];
      r.job = job;
      r.record = run_episode(sim, *controller, driver, sc.time_limit,
                             run_seed(options.seed, sc.name, job.run));
      if (recorder) recorder->close();
      r.metrics = compute_metrics(r.record, options.clear_distance);
      if (job.sweep) {
        r.record.steps.clear();
        r.record.steps.shrink_to_fit();
        r.record.people_path.clear();
        r.record.people_path.shrink_to_fit();
      }
    } catch (...) {
#pragma omp critical(cdds_eval_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  return results;
}

}  // namespace cdds::eval
