// consumer_cxx POLICY.h5 IN.cddsrec OUT.cddsrec: a C++ controller of the installed runtime
// (tests/install). Plays a recording of `cdds eval --record-inputs` through the policy with the
// C++ API, as the build tree's cdds_replay does, and writes the calls with its outputs.
#include <cstdio>
#include <exception>

#include "cdds/core/error.hpp"
#include "cdds/deploy/policy.hpp"
#include "cdds/deploy/recording.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: consumer_cxx POLICY.h5 IN.cddsrec OUT.cddsrec\n");
    return 2;
  }
  try {
    cdds::deploy::Policy policy = cdds::deploy::Policy::load(argv[1]);
    const cdds::deploy::Recording in = cdds::deploy::read_recording(argv[2]);
    const cdds::deploy::Recording out = cdds::deploy::replay(policy, in);
    cdds::deploy::write_recording(argv[3], out);
    std::printf("%zu calls, %d beams\n", out.calls.size(), policy.meta().lidar_beams);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer_cxx: %s\n", e.what());
    return 1;
  }
  return 0;
}
