#include "cdds/train/checkpoint.hpp"

#include "cdds/core/error.hpp"
#include "cdds/io/h5_checksum.hpp"

namespace cdds::train {

namespace {
std::string join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "/" + name;
}
}  // namespace

void H5StateWriter::floats(const std::string& name, float* data, size_t n) {
  file_.write(join(prefix_, name), data, {n});
}
void H5StateWriter::doubles(const std::string& name, double* data, size_t n) {
  file_.write(join(prefix_, name), data, {n});
}
void H5StateWriter::int64s(const std::string& name, int64_t* data, size_t n) {
  file_.write(join(prefix_, name), data, {n});
}
void H5StateWriter::uint64s(const std::string& name, uint64_t* data, size_t n) {
  file_.write(join(prefix_, name), data, {n});
}

void H5StateReader::floats(const std::string& name, float* data, size_t n) {
  file_.read(join(prefix_, name), data, n);
}
void H5StateReader::doubles(const std::string& name, double* data, size_t n) {
  file_.read(join(prefix_, name), data, n);
}
void H5StateReader::int64s(const std::string& name, int64_t* data, size_t n) {
  file_.read(join(prefix_, name), data, n);
}
void H5StateReader::uint64s(const std::string& name, uint64_t* data, size_t n) {
  file_.read(join(prefix_, name), data, n);
}

void save_checkpoint(const std::string& path, const CheckpointHeader& header,
                     const VisitAll& visit_all) {
  io::AtomicH5Writer writer(path);
  io::H5File& f = writer.file();
  f.set_attribute("", "format", kCheckpointFormat);
  f.set_attribute("", "format_version", static_cast<int64_t>(kCheckpointVersion));
  f.write_string("config/yaml", header.config_yaml);
  f.write_string("config/hash", header.config_hash);
  int64_t episodes = header.episodes;
  f.write("progress/episodes", &episodes, {});
  visit_all([&](const std::string& prefix, const ComponentVisit& visit) {
    H5StateWriter w(f, prefix);
    visit(w);
  });
  io::write_checksums(f);
  writer.commit();
}

static io::H5File open_checkpoint(const std::string& path) {
  io::H5File f = io::H5File::open_read(path);  // its digest first (`--require-digest`: required)
  if (!f.file_digest().present)
    io::warn_once(path + ": no file digest (written before cdds wrote them), read by HDF5 "
                  "unverified; the next checkpoint of the run will have one");
  if (!f.has_attribute("", "format") || f.attribute("", "format") != kCheckpointFormat)
    throw InputError(path + ": not a cdds checkpoint (no format=\"" + kCheckpointFormat +
                     "\" attribute)");
  const int64_t version = f.attribute_int("", "format_version");
  if (version != kCheckpointVersion)
    throw InputError(path + ": checkpoint format version " + std::to_string(version) +
                     ", this cdds reads version " + std::to_string(kCheckpointVersion));
  // Every dataset against its checksum (docs/formats.md, "Checksums") before any is used.
  if (!io::verify_checksums(f).present)
    io::warn_once(path + ": no content checksum (written before cdds checked them), loaded "
                  "unverified; the next checkpoint of the run will have one");
  return f;
}

CheckpointHeader read_checkpoint_header(const std::string& path) {
  io::H5File f = open_checkpoint(path);
  CheckpointHeader h;
  h.config_yaml = f.read_string("config/yaml");
  h.config_hash = f.read_string("config/hash");
  h.episodes = f.read_int64("progress/episodes");
  return h;
}

void load_checkpoint(const std::string& path, const VisitAll& visit_all) {
  io::H5File f = open_checkpoint(path);
  visit_all([&](const std::string& prefix, const ComponentVisit& visit) {
    H5StateReader r(f, prefix);
    visit(r);
  });
}

}  // namespace cdds::train
