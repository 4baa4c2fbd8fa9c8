// cdds_replay: plays a recording's inputs (cdds/deploy/recording.hpp) through a policy and
// writes what it returned, as a recording of the same calls. Runs where the runtime runs (the
// cross tests run its aarch64 build under qemu and compare with the x86-64 one;
// tools/count_arm64.py counts its instructions per call).
//   cdds_replay [--require-digest] POLICY.h5 IN.cddsrec OUT.cddsrec
// --require-digest: refuse a policy file without a whole-file digest (docs/formats.md).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "cdds/core/error.hpp"
#include "cdds/deploy/policy.hpp"
#include "cdds/deploy/recording.hpp"

int main(int argc, char** argv) {
  cdds::deploy::LoadOptions options;
  if (argc > 1 && std::strcmp(argv[1], "--require-digest") == 0) {
    options.require_digest = true;
    --argc;
    ++argv;
  }
  if (argc != 4) {
    std::fprintf(stderr, "usage: cdds_replay [--require-digest] POLICY.h5 IN.cddsrec OUT.cddsrec\n");
    return 2;
  }
  try {
    cdds::deploy::Policy policy = cdds::deploy::Policy::load(argv[1], options);
    const cdds::deploy::Recording in = cdds::deploy::read_recording(argv[2]);
    if (in.beams != policy.meta().lidar_beams) {
      throw cdds::InputError(std::string(argv[2]) + ": scans of " + std::to_string(in.beams) +
                             " beams, " + argv[1] + " takes " +
                             std::to_string(policy.meta().lidar_beams));
    }
    cdds::deploy::write_recording(argv[3], cdds::deploy::replay(policy, in));
  } catch (const cdds::InputError& e) {
    std::fprintf(stderr, "cdds_replay: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdds_replay: %s\n", e.what());
    return 1;
  }
  return 0;
}
