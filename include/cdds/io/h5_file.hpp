// A small RAII wrapper over the HDF5 C API, used by checkpoints and by the exported actor.
//
// Datasets are addressed by slash paths ("td3/actor/layer0/W"); writing one creates the groups
// on its way. Every array is stored contiguously and written with one H5Dwrite, so that a replay
// buffer of a million transitions writes at disk speed. HDF5's own error-stack printing is
// silenced: every failure becomes one exception with a one-line message naming the file and the
// dataset. Reading a file that is missing, truncated, corrupt, not HDF5 or laid out differently
// gives a cdds::InputError, never a crash.
//
// Scalars are datasets of shape {} (one element). Strings are fixed-length UTF-8 scalars;
// reading also accepts variable-length strings written by other tools (h5py).
//
// The HDF5 library installed is the serial (not thread-safe) build: use H5File from one thread
// at a time (load models before a parallel region, write checkpoints from the main thread).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cdds/core/error.hpp"
#include "cdds/io/file_digest.hpp"

namespace cdds::io {

class H5File {
 public:
  // Creates (truncating) a file for writing, with an HDF5 user block of `user_block` bytes (0:
  // none; else a power of two >= 512) that HDF5 leaves alone (AtomicH5Writer writes the file's
  // digest there). RuntimeError if it cannot be created.
  static H5File create(const std::string& path, size_t user_block = 0);
  // Opens an existing file read-only, after checking its whole-file digest with plain reads
  // (file_digest.hpp): a file whose digest does not match, or one without a digest under
  // DigestRule::kRequire, is an InputError before any HDF5 call on it. A missing, truncated,
  // corrupt or non-HDF5 file is an InputError "<path>: not a readable HDF5 file (...)".
  static H5File open_read(const std::string& path, DigestRule rule = DigestRule::kAllowAbsent);

  H5File(H5File&& other) noexcept;
  H5File& operator=(H5File&& other) noexcept;
  H5File(const H5File&) = delete;
  H5File& operator=(const H5File&) = delete;
  ~H5File();

  // Writes `data` (row-major, product(shape) elements) as dataset `name`, replacing any dataset
  // of that name. Intermediate groups are created.
  void write(const std::string& name, const float* data, const std::vector<size_t>& shape);
  void write(const std::string& name, const double* data, const std::vector<size_t>& shape);
  void write(const std::string& name, const int64_t* data, const std::vector<size_t>& shape);
  void write(const std::string& name, const uint64_t* data, const std::vector<size_t>& shape);
  void write_string(const std::string& name, const std::string& value);

  // Whether a dataset or group exists at `name`.
  bool has(const std::string& name) const;
  // Shape of a dataset ({} for a scalar). InputError if missing, or if a file opened for
  // reading claims more elements than it has bytes (a corrupt file).
  std::vector<size_t> shape(const std::string& name) const;
  // Number of elements of a dataset (1 for a scalar). InputError if missing.
  size_t size(const std::string& name) const;
  // What `name` is: "group", or a dataset's element type ("float32", "float64", "int64",
  // "uint64", "string", or another type's description, e.g. "int16"). InputError if missing.
  std::string type_name(const std::string& name) const;
  // Names of the direct children (groups and datasets) of a group ("" or "/" for the root),
  // in alphabetical order. InputError if the group is missing.
  std::vector<std::string> children(const std::string& group) const;

  // Reads exactly `n` elements. InputError naming file and dataset if the dataset is missing,
  // holds another number of elements or another element type (no silent conversion).
  void read(const std::string& name, float* out, size_t n) const;
  void read(const std::string& name, double* out, size_t n) const;
  void read(const std::string& name, int64_t* out, size_t n) const;
  void read(const std::string& name, uint64_t* out, size_t n) const;
  std::vector<float> read_floats(const std::string& name) const;
  std::vector<double> read_doubles(const std::string& name) const;
  std::vector<int64_t> read_int64s(const std::string& name) const;
  std::vector<uint64_t> read_uint64s(const std::string& name) const;
  // A scalar dataset (shape {} or any shape with one element).
  double read_double(const std::string& name) const;
  int64_t read_int64(const std::string& name) const;
  std::string read_string(const std::string& name) const;

  // String and integer attributes of a group or dataset ("" or "/" for the file's root group).
  // Setting replaces an attribute of the same name.
  void set_attribute(const std::string& object, const std::string& key, const std::string& value);
  void set_attribute(const std::string& object, const std::string& key, int64_t value);
  bool has_attribute(const std::string& object, const std::string& key) const;
  // InputError if missing or of another type.
  std::string attribute(const std::string& object, const std::string& key) const;
  int64_t attribute_int(const std::string& object, const std::string& key) const;

  // Flushes and closes the file (errors are reported, unlike in the destructor). Idempotent.
  void close();
  // The checksum (cdds/io/h5_checksum.hpp) of a dataset written through this handle, computed
  // from the data as it was written, or nullptr: write_checksums() needs no second pass over
  // a checkpoint's replay buffer.
  const std::string* written_digest(const std::string& name) const;
  // What open_read found of the file's digest (present = false for a file of before them, and
  // for a file opened for writing).
  const FileDigest& file_digest() const { return file_digest_; }
  bool is_open() const { return id_ >= 0; }
  const std::string& path() const { return path_; }

 private:
  H5File(int64_t id, std::string path, bool writable);

  // Element kinds of the numeric datasets.
  enum class Kind { kFloat32, kFloat64, kInt64, kUint64 };
  void write_numeric(const std::string& name, const void* data, const std::vector<size_t>& shape,
                     Kind kind);
  void read_numeric(const std::string& name, void* out, size_t n, Kind kind) const;
  int64_t open_dataset(const std::string& name) const;  // InputError if missing
  int64_t open_object(const std::string& name) const;   // group or dataset
  void require_writable(const std::string& what) const;
  [[noreturn]] void fail_read(const std::string& name, const std::string& what) const;
  // Opens attribute `key` of `object`, checks that it is one value of HDF5 type class
  // `type_class` (`noun`: "string", "integer" in messages) and calls read(attribute, type);
  // a missing attribute, another class or size, or read returning false is an InputError.
  void read_scalar_attribute(const std::string& object, const std::string& key, int type_class,
                             const std::string& noun,
                             const std::function<bool(int64_t attr, int64_t type)>& read) const;

  int64_t id_ = -1;  // hid_t of the file, -1 once closed
  std::string path_;
  bool writable_ = false;
  // Bytes of a file opened for reading (0 when writing): no dataset of it can hold more
  // elements, nor a string more bytes, so a corrupt shape is refused before anything is
  // allocated for it (found by fuzzing, docs/results.md).
  uint64_t file_bytes_ = 0;
  FileDigest file_digest_;
  std::map<std::string, std::string> written_digests_;  // dataset path -> record digest
};

// Writes `path` atomically: everything goes to "<path>.tmp-<pid>" in the same directory, which
// commit() flushes, closes, seals (the whole-file digest into its user block of
// kUserBlockBytes, file_digest.hpp) and renames over `path`. Until commit() an existing file at `path` is
// untouched; destroyed without commit() (an exception, a signal handled by unwinding), the
// temporary file is removed. One writer per path at a time in a process (the temporary's name
// is derived from the path and the process id).
class AtomicH5Writer {
 public:
  explicit AtomicH5Writer(std::string path);
  AtomicH5Writer(const AtomicH5Writer&) = delete;
  AtomicH5Writer& operator=(const AtomicH5Writer&) = delete;
  ~AtomicH5Writer();

  H5File& file() { return file_; }
  const std::string& temp_path() const { return temp_path_; }
  // RuntimeError if the flush or the rename fails (the temporary is then removed).
  void commit();

 private:
  std::string path_;
  std::string temp_path_;
  H5File file_;
  bool committed_ = false;
};

}  // namespace cdds::io
