// cdds_resave: loads an actor.h5 (verifying its checksums) and writes it again with save_actor,
// on the machine it runs on, with its whole-file digest. The cross tests write a policy on
// aarch64 (under qemu) this way and load it on x86-64, and the reverse.
//   cdds_resave [--require-digest] IN.h5 OUT.h5
// Prints the loaded file's content checksum (root attribute content_sha256). --require-digest
// refuses an IN.h5 without a digest (docs/formats.md, "File digest").
#include <cstdio>
#include <cstring>
#include <exception>

#include "cdds/core/error.hpp"
#include "cdds/deploy/actor_model.hpp"

int main(int argc, char** argv) {
  cdds::deploy::LoadOptions options;
  if (argc > 1 && std::strcmp(argv[1], "--require-digest") == 0) {
    options.require_digest = true;
    --argc;
    ++argv;
  }
  if (argc != 3) {
    std::fprintf(stderr, "usage: cdds_resave [--require-digest] IN.h5 OUT.h5\n");
    return 2;
  }
  try {
    const cdds::deploy::ActorModel model = cdds::deploy::load_actor(argv[1], options);
    cdds::deploy::save_actor(argv[2], model);
    std::printf("%s\n", model.content_sha256.c_str());
  } catch (const cdds::InputError& e) {
    std::fprintf(stderr, "cdds_resave: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cdds_resave: %s\n", e.what());
    return 1;
  }
  return 0;
}
