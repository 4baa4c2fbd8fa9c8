// Each subcommand of `cdds` lives in its own file, cmd_<name>.cpp, and registers itself with
// register_<name>(parent). main() calls every register function; `bench` is a group whose
// children (bench env, bench td3, bench inference) register on it.
//
// A subcommand's callback throws cdds::InputError for bad input (exit code 2) and
// cdds::RuntimeError for failures (exit code 1); main() prints the one-line message. A callback
// that wants another exit code sets g_exit_code.
#pragma once

#include <CLI/CLI.hpp>

namespace cdds::cli {

extern int g_exit_code;

// The commit the build was made from (12 hex digits, "-dirty" when tracked files differed, or
// "unknown"; tools/git_revision.cmake) and its -march flag ("" for none); build_info.cpp.
const char* git_revision();
const char* instruction_set();
// The release, project(VERSION) of CMakeLists.txt (the packages' and the CMake package's too).
const char* version();
// A file of the shipped data (policies/, configs/, worlds/) by its path in the checkout:
// PREFIX/share/cdds/PATH for an installed cdds (PREFIX/bin/cdds), else the checkout's
// (data_path.cpp).
std::string data_path(const std::string& path);

void register_scan(CLI::App& app);         // cmd_scan.cpp
void register_eval(CLI::App& app);         // cmd_eval.cpp
void register_train(CLI::App& app);        // cmd_train.cpp
void register_export(CLI::App& app);       // cmd_export.cpp
void register_plot(CLI::App& app);         // cmd_plot.cpp
void register_drive(CLI::App& app);        // cmd_drive.cpp
void register_inspect(CLI::App& app);      // cmd_inspect.cpp
void register_bench_env(CLI::App& bench);  // cmd_bench_env.cpp
void register_bench_inference(CLI::App& bench);  // cmd_bench_inference.cpp
void register_bench_td3(CLI::App& bench);  // cmd_bench_td3.cpp (bench td3, bench pendulum)

}  // namespace cdds::cli
