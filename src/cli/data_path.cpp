// Where the shipped data is: beside an installed cdds (PREFIX/bin/cdds and PREFIX/share/cdds,
// cmake/cdds_install.cmake), else in the checkout the build was made from.
#include <unistd.h>

#include <climits>
#include <fstream>
#include <string>

#include "commands.hpp"

#ifndef CDDS_BIN_TO_DATA
#define CDDS_BIN_TO_DATA "../share/cdds"
#endif

namespace cdds::cli {

std::string data_path(const std::string& path) {
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    std::string dir(exe, static_cast<size_t>(n));
    dir.erase(dir.rfind('/') + 1);
    const std::string installed = dir + CDDS_BIN_TO_DATA + "/" + path;
    if (std::ifstream(installed)) return installed;
  }
  return std::string(CDDS_SOURCE_DIR) + "/" + path;
}

}  // namespace cdds::cli
