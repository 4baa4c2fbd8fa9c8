// cdds inspect FILE: what an actor.h5 or checkpoint.h5 holds and whether it verifies
// (docs/formats.md). The whole-file digest comes first, with plain reads: a file that does not
// match it is refused (exit 2, one line) before HDF5 reads it. Everything readable is printed
// next, straight from the datasets, so that a corrupt file still shows what it is; then the
// verdict: exit 0 when every checksum matches and the file loads (a file of before digests or
// checksums: 0 with a warning), 2 with a one-line error naming the file and the item otherwise.
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cdds/deploy/actor_model.hpp"
#include "cdds/io/h5_checksum.hpp"
#include "cdds/io/h5_file.hpp"
#include "cdds/train/checkpoint.hpp"
#include "commands.hpp"

namespace cdds::cli {

namespace {

std::string shape_text(const std::vector<size_t>& shape) {
  if (shape.empty()) return "scalar";
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// A dataset's value when it is one number or a string, else its type and shape.
std::string value_text(const io::H5File& f, const std::string& name) {
  const std::string type = f.type_name(name);
  if (type == "string") return "\"" + f.read_string(name) + "\"";
  const std::vector<size_t> shape = f.shape(name);
  if (f.size(name) == 1 && (type == "float64" || type == "float32"))
    return number(type == "float64" ? f.read_double(name) : f.read_floats(name)[0]);
  if (f.size(name) == 1 && type == "int64") return std::to_string(f.read_int64(name));
  if (type == "int64" && f.size(name) <= 16) {
    std::string s = "[";
    const std::vector<int64_t> v = f.read_int64s(name);
    for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
    return s + "]";
  }
  return type + " " + shape_text(shape);
}

// "25 -> 256 -> 2": layer sizes from group/layer<i>/{W,b}; 2-D W (actor.h5) or flat W with
// its b giving the rows (checkpoint.h5).
std::string layer_chain(const io::H5File& f, const std::string& group) {
  std::string chain;
  for (size_t i = 0;; ++i) {
    const std::string layer = group + "/layer" + std::to_string(i);
    if (!f.has(layer + "/W") || !f.has(layer + "/b")) break;
    const size_t out = f.size(layer + "/b");
    const size_t in = out > 0 ? f.size(layer + "/W") / out : 0;
    if (i == 0) chain = std::to_string(in);
    chain += " -> " + std::to_string(out);
  }
  return chain.empty() ? "(none found)" : chain;
}

void print_actor(const io::H5File& f) {
  std::printf("layers: %s", layer_chain(f, "actor").c_str());
  if (f.has("actor/activations") && f.type_name("actor/activations") == "string")
    std::printf(" (%s)", f.read_string("actor/activations").c_str());
  std::printf("\n");
  for (const std::string& name : io::list_datasets(f)) {
    if (name.rfind("actor/layer", 0) == 0)
      std::printf("  %-28s %s %s\n", name.c_str(), f.type_name(name).c_str(),
                  shape_text(f.shape(name)).c_str());
  }
  std::printf("deployment settings (meta/):\n");
  for (const std::string& name : io::list_datasets(f)) {
    if (name.rfind("meta/", 0) == 0 && name != "meta/config_hash" && name != "meta/git_revision")
      std::printf("  %-28s %s\n", name.substr(5).c_str(), value_text(f, name).c_str());
  }
  for (const char* item : {"meta/config_hash", "meta/git_revision"}) {
    if (f.has(item)) std::printf("%s: %s\n", item + 5, value_text(f, item).c_str());
  }
}

void print_checkpoint(const io::H5File& f) {
  if (f.has("progress/episodes"))
    std::printf("episodes: %s\n", value_text(f, "progress/episodes").c_str());
  std::printf("actor layers: %s\n", layer_chain(f, "td3/actor").c_str());
  std::printf("critic layers: %s\n", layer_chain(f, "td3/critic1").c_str());
  std::printf("replay buffer: %s\n", f.has("replay") ? "stored" : "not stored");
  if (f.has("config/hash")) std::printf("config_hash: %s\n", value_text(f, "config/hash").c_str());
  std::printf("git_revision: not stored in checkpoints (the run's summary.json has it)\n");
  if (f.has("config/yaml") && f.type_name("config/yaml") == "string") {
    std::printf("config (config/yaml):\n");
    std::istringstream in(f.read_string("config/yaml"));
    for (std::string line; std::getline(in, line);) std::printf("  %s\n", line.c_str());
  }
}

void inspect(const std::string& path) {
  const io::H5File f = io::H5File::open_read(path);
  const std::string format = f.has_attribute("", "format") ? f.attribute("", "format") : "";
  const bool actor = format == deploy::kActorFormat;
  const bool checkpoint = format == train::kCheckpointFormat;
  if (!actor && !checkpoint) {
    throw InputError(path + ": /@format: " +
                     (format.empty() ? std::string("missing") : "\"" + format + "\"") +
                     ": neither a cdds actor (\"cdds-actor\") nor a checkpoint (\"cdds-checkpoint\")");
  }
  const std::vector<std::string> names = io::list_datasets(f);
  size_t bytes = 0;
  for (const std::string& name : names) {
    const std::string type = f.type_name(name);
    bytes += type == "string" ? f.read_string(name).size() : f.size(name) * (type == "float32" ? 4 : 8);
  }
  std::printf("%s: %s (%s, format version %lld), %zu datasets, %.3g MB of data\n", path.c_str(),
              actor ? "exported actor" : "training checkpoint", format.c_str(),
              static_cast<long long>(f.attribute_int("", "format_version")), names.size(),
              bytes / 1e6);
  if (actor) {
    print_actor(f);
  } else {
    print_checkpoint(f);
  }
  const io::FileDigest& digest = f.file_digest();
  if (digest.present) {
    std::printf("file digest: verified (sha256 %s of the %llu bytes after the %zu-byte user "
                "block)\n",
                digest.sha256.c_str(), static_cast<unsigned long long>(digest.bytes),
                io::kUserBlockBytes);
  } else {
    std::printf("file digest: absent (written before cdds wrote them: HDF5 read it unverified, "
                "--require-digest refuses it)\n");
  }
  const bool has_sum = f.has_attribute("", io::kContentChecksumKey);
  std::printf("content_sha256: %s\n",
              has_sum ? f.attribute("", io::kContentChecksumKey).c_str() : "(none)");
  std::fflush(stdout);
  // The verdict: the checksums, then (actors) every check load_actor makes.
  const io::ChecksumCheck check = io::verify_checksums(f);
  if (actor) {
    deploy::load_actor(path);
  } else {
    train::read_checkpoint_header(path);
  }
  if (check.present) {
    std::printf("verifies: yes (%zu datasets match their SHA-256%s)\n", check.datasets,
                actor ? "; load_actor accepts it" : "");
  } else {
    std::printf("verifies: no checksum (written before cdds checked them); re-export it once: %s\n",
                actor ? ("cdds export --actor " + path + " --out NEW.h5").c_str()
                      : "the run's next checkpoint will have one");
  }
}

}  // namespace

void register_inspect(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "inspect", "What an actor.h5 or checkpoint.h5 holds (layers, deployment settings, config, "
                 "revision, file digest, checksum) and whether it verifies; exit 2 if it does "
                 "not");
  cmd->add_option("file", *path, "An exported actor or a training checkpoint")->required();
  cmd->callback([path] { inspect(*path); });
}

}  // namespace cdds::cli
