#include "cdds/train/snapshots.hpp"

#include <algorithm>
#include <cstdio>

namespace cdds::train {

std::string snapshot_name(int64_t env_steps) {
  char name[40];
  std::snprintf(name, sizeof name, "actor_%09lld.h5", static_cast<long long>(env_steps));
  return name;
}

std::vector<std::pair<int64_t, std::filesystem::path>> list_snapshots(
    const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  std::vector<std::pair<int64_t, fs::path>> found;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return found;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    long long steps = 0;
    int used = 0;
    if (std::sscanf(name.c_str(), "actor_%lld.h5%n", &steps, &used) == 1 &&
        used == static_cast<int>(name.size()))
      found.emplace_back(steps, entry.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace cdds::train
