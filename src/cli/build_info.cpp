// What the build was made from: the only file that includes the generated revision header, so
// that a new commit recompiles this file alone.
#include "cdds_git_revision.h"
#include "commands.hpp"

namespace cdds::cli {

const char* git_revision() { return CDDS_GIT_REVISION; }

const char* instruction_set() { return CDDS_INSTRUCTION_SET; }

const char* version() { return CDDS_VERSION; }

}  // namespace cdds::cli
