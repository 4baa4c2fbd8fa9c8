// cdds drive: drive the simulated chair yourself, in a window (cdds/drive/drive_window.hpp).
#include "cdds/drive/drive_window.hpp"
#include "commands.hpp"

namespace cdds::cli {

void register_drive(CLI::App& app) {
  auto o = std::make_shared<drive::WindowOptions>();
  o->drive.policy = data_path("policies/cdds_default.h5");
  CLI::App* cmd = app.add_subcommand(
      "drive", "Drive the chair in a window by game controller or keyboard, with assistance");
  cmd->add_option("--world", o->drive.world, "World or scenario file")->required();
  cmd->add_option("--policy", o->drive.policy, "Actor for the cdds assistance (default: shipped)");
  cmd->add_option("--assistance", o->drive.assistance, "brs, vfh or cdds at the start")
      ->check(CLI::IsMember({"brs", "vfh", "cdds"}))
      ->capture_default_str();
  cmd->add_option("--seed", o->drive.seed, "Seed of the random boxes and the LiDAR noise");
  cmd->add_option("--out", o->out, "Directory for the drive's results")->required();
  cmd->add_option("--script", o->script, "Timed key or stick events instead of a person");
  cmd->add_option("--screenshot", o->screenshot, "PNG of the window at the end");
  cmd->add_option("--screenshot-at", o->screenshot_at, "...or at this simulated time (s)");
  cmd->add_option("--speed", o->speed, "Simulated seconds per wall second")->capture_default_str();
  cmd->add_flag("--exit-on-end", o->exit_on_end, "Quit when the run ends (always with --script)");
  cmd->add_option("--deadzone", o->deadzone, "Game controller stick dead zone")->capture_default_str();
  cmd->callback([o] {
    g_exit_code = drive::run_drive_window(*o, "cdds drive --world " + o->drive.world);
  });
}

}  // namespace cdds::cli
