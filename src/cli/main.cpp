// cdds: train, evaluate and export assisted-driving policies. See README.md.
#include <cstdio>
#include <exception>

#include "cdds/core/error.hpp"
#include "cdds/io/file_digest.hpp"
#include "commands.hpp"

namespace cdds::cli {
int g_exit_code = 0;
}

int main(int argc, char** argv) {
  CLI::App app{"cdds: a TD3 assisted-driving system for electric wheelchairs"};
  app.require_subcommand(1);
  // Before or after the subcommand (fallthrough: the subcommands pass it up to here).
  app.fallthrough();
  app.add_flag_callback("--require-digest", [] { cdds::io::require_file_digests(true); },
                        "Refuse an HDF5 file (actor, checkpoint) without a whole-file digest, "
                        "before HDF5 reads it (docs/formats.md, \"File digest\")");
  const char* set = cdds::cli::instruction_set();
  const char* march = set[0] ? set : "no -march flag";
  app.set_version_flag("--version",
                       std::string("cdds ") + cdds::cli::version() + " (" +
                           cdds::cli::git_revision() + "), built with " + march);
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks: environment, TD3, inference speed");
  bench->require_subcommand(1);
  cdds::cli::register_scan(app);
  cdds::cli::register_eval(app);
  cdds::cli::register_train(app);
  cdds::cli::register_export(app);
  cdds::cli::register_plot(app);
  cdds::cli::register_drive(app);
  cdds::cli::register_inspect(app);
  cdds::cli::register_bench_env(*bench);
  cdds::cli::register_bench_inference(*bench);
  cdds::cli::register_bench_td3(*bench);
  (void)bench;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  } catch (const cdds::InputError& e) {
    std::fprintf(stderr, "cdds: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdds: error: %s\n", e.what());
    return 1;
  }
  return cdds::cli::g_exit_code;
}
