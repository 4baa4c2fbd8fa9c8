// The actor snapshots a run keeps in RUN/snapshots/ (checkpoint.snapshot_every): their names and
// how to list them. Written by `cdds train`, read by `cdds export --which average` and by the
// resume, which removes those past its checkpoint.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace cdds::train {

// actor_<env steps, at least 9 digits>.h5
std::string snapshot_name(int64_t env_steps);

// The snapshots in `dir` as (env steps, path), by step; other files are skipped, and a missing
// directory has none.
std::vector<std::pair<int64_t, std::filesystem::path>> list_snapshots(
    const std::filesystem::path& dir);

}  // namespace cdds::train
