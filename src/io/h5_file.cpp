#include "cdds/io/h5_file.hpp"

#include "cdds/core/one_line.hpp"
#include "cdds/io/h5_checksum.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <type_traits>
#include <utility>

namespace cdds::io {

static_assert(std::is_same_v<hid_t, int64_t>, "H5File stores hid_t as int64_t");

namespace {

// Turns off HDF5's printing of its error stack to stderr; failures surface as exceptions.
void silence_hdf5() {
  static std::once_flag once;
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

// The most specific description on HDF5's error stack ("truncated file: eof = ..."), i.e. the
// last one walking down from the API call, then clears the stack. Empty if the stack is empty.
std::string hdf5_detail() {
  std::string detail;
  auto walk = [](unsigned n, const H5E_error2_t* err, void* data) -> herr_t {
    auto* out = static_cast<std::string*>(data);
    (void)n;
    if (err->desc != nullptr && err->desc[0] != '\0') *out = err->desc;
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk, &detail);
  H5Eclear2(H5E_DEFAULT);
  return detail;
}

std::string with_detail(const std::string& what) {
  const std::string d = hdf5_detail();
  return d.empty() ? what : what + " (" + d + ")";
}

// Owns one HDF5 identifier and closes it with the matching H5?close.
class Hid {
 public:
  using Closer = herr_t (*)(hid_t);
  Hid(hid_t id, Closer closer) : id_(id), closer_(closer) {}
  Hid(Hid&& o) noexcept : id_(std::exchange(o.id_, -1)), closer_(o.closer_) {}
  Hid(const Hid&) = delete;
  Hid& operator=(const Hid&) = delete;
  Hid& operator=(Hid&&) = delete;
  ~Hid() {
    if (id_ >= 0) closer_(id_);
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  Closer closer_;
};

hid_t file_type(int kind) {
  switch (kind) {
    case 0: return H5T_IEEE_F32LE;
    case 1: return H5T_IEEE_F64LE;
    case 2: return H5T_STD_I64LE;
    default: return H5T_STD_U64LE;
  }
}

hid_t memory_type(int kind) {
  switch (kind) {
    case 0: return H5T_NATIVE_FLOAT;
    case 1: return H5T_NATIVE_DOUBLE;
    case 2: return H5T_NATIVE_INT64;
    default: return H5T_NATIVE_UINT64;
  }
}

size_t kind_bytes(int kind) { return kind == 0 ? 4 : 8; }

const char* kind_name(int kind) {
  static const char* names[] = {"float32", "float64", "int64", "uint64"};
  return names[kind];
}

// A readable name of a stored type ("float32", "int16", "string", ...).
std::string describe_type(hid_t type) {
  const H5T_class_t cls = H5Tget_class(type);
  const size_t bits = H5Tget_size(type) * 8;
  switch (cls) {
    case H5T_FLOAT: return "float" + std::to_string(bits);
    case H5T_INTEGER:
      return (H5Tget_sign(type) == H5T_SGN_NONE ? "uint" : "int") + std::to_string(bits);
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    default: return "type class " + std::to_string(static_cast<int>(cls));
  }
}

bool type_matches(hid_t type, int kind) {
  const H5T_class_t cls = H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  switch (kind) {
    case 0: return cls == H5T_FLOAT && size == 4;
    case 1: return cls == H5T_FLOAT && size == 8;
    case 2: return cls == H5T_INTEGER && size == 8 && H5Tget_sign(type) == H5T_SGN_2;
    default: return cls == H5T_INTEGER && size == 8 && H5Tget_sign(type) == H5T_SGN_NONE;
  }
}

// "a/b/c" from "/a/b/c" or "a/b/c"; "" for the root. Rejects empty components ("a//b").
std::string normalise(const std::string& name) {
  std::string n = name;
  while (!n.empty() && n.front() == '/') n.erase(n.begin());
  while (!n.empty() && n.back() == '/') n.pop_back();
  if (n.find("//") != std::string::npos) throw InputError("bad HDF5 path '" + name + "'");
  return n;
}

// Reads a string from a dataset or an attribute of string type `type` with one element.
template <class ReadFn>
bool read_string_value(hid_t type, ReadFn read, std::string* out) {
  if (H5Tget_class(type) != H5T_STRING) return false;
  Hid mem(H5Tcopy(H5T_C_S1), H5Tclose);
  if (H5Tis_variable_str(type) > 0) {
    H5Tset_size(mem.get(), H5T_VARIABLE);
    H5Tset_cset(mem.get(), H5Tget_cset(type));
    char* buf = nullptr;
    if (read(mem.get(), static_cast<void*>(&buf)) < 0) return false;
    *out = buf != nullptr ? std::string(buf) : std::string();
    H5free_memory(buf);
    return true;
  }
  const size_t size = H5Tget_size(type);
  const H5T_str_t pad = H5Tget_strpad(type);
  H5Tset_size(mem.get(), size);
  H5Tset_strpad(mem.get(), pad);
  H5Tset_cset(mem.get(), H5Tget_cset(type));
  std::string buf(size + 1, '\0');
  if (read(mem.get(), static_cast<void*>(buf.data())) < 0) return false;
  buf.resize(std::strlen(buf.c_str()));
  if (pad == H5T_STR_SPACEPAD) {
    while (!buf.empty() && buf.back() == ' ') buf.pop_back();
  }
  *out = std::move(buf);
  return true;
}

// A fixed-length UTF-8 string type for `value` (at least one byte, NUL padded).
Hid string_type(const std::string& value) {
  Hid t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), value.empty() ? 1 : value.size());
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

Hid file_access_plist() {
  Hid fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  // Closing the file closes everything still open in it, so close() really releases the file.
  H5Pset_fclose_degree(fapl.get(), H5F_CLOSE_STRONG);
  return fapl;
}

// An object creation property list (class H5P_GROUP_CREATE, H5P_DATASET_CREATE or
// H5P_FILE_CREATE) that stamps no times on the object: without it HDF5 writes each object's
// creation and modification time, and two writes of the same content differ.
Hid untimed(hid_t cls) {
  Hid plist(H5Pcreate(cls), H5Pclose);
  H5Pset_obj_track_times(plist.get(), 0);
  return plist;
}

// Creates the groups on the way to dataset `n` ("a/b/c": a and a/b) that do not exist yet,
// untimed.
void make_parents(hid_t file, const std::string& n) {
  Hid gcpl = untimed(H5P_GROUP_CREATE);
  for (size_t slash = n.find('/'); slash != std::string::npos; slash = n.find('/', slash + 1)) {
    const std::string group = n.substr(0, slash);
    if (H5Lexists(file, group.c_str(), H5P_DEFAULT) > 0) continue;
    Hid g(H5Gcreate2(file, group.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), H5Gclose);
  }
  H5Eclear2(H5E_DEFAULT);
}

size_t element_count(hid_t space) {
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  return n < 0 ? 0 : static_cast<size_t>(n);
}

}  // namespace

H5File::H5File(int64_t id, std::string path, bool writable)
    : id_(id), path_(std::move(path)), writable_(writable) {}

H5File::H5File(H5File&& other) noexcept
    : id_(std::exchange(other.id_, -1)), path_(std::move(other.path_)),
      writable_(other.writable_), file_bytes_(other.file_bytes_),
      file_digest_(std::move(other.file_digest_)),
      written_digests_(std::move(other.written_digests_)) {}

H5File& H5File::operator=(H5File&& other) noexcept {
  if (this != &other) {
    if (id_ >= 0) H5Fclose(id_);
    id_ = std::exchange(other.id_, -1);
    path_ = std::move(other.path_);
    writable_ = other.writable_;
    file_bytes_ = other.file_bytes_;
    file_digest_ = std::move(other.file_digest_);
    written_digests_ = std::move(other.written_digests_);
  }
  return *this;
}

H5File::~H5File() {
  if (id_ >= 0) {
    H5Fclose(id_);
    H5Eclear2(H5E_DEFAULT);
  }
}

H5File H5File::create(const std::string& path, size_t user_block) {
  silence_hdf5();
  Hid fapl = file_access_plist();
  Hid fcpl = untimed(H5P_FILE_CREATE);  // the root group
  if (user_block > 0 && H5Pset_userblock(fcpl.get(), user_block) < 0)
    throw RuntimeError(with_detail(path + ": bad HDF5 user block size " + std::to_string(user_block)));
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get());
  if (id < 0) throw RuntimeError(with_detail(path + ": cannot create HDF5 file"));
  return H5File(id, path, true);
}

H5File H5File::open_read(const std::string& path, DigestRule rule) {
  silence_hdf5();
  const std::string prefix = path + ": not a readable HDF5 file";
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(prefix + " (no such file)");
  if (std::filesystem::is_directory(path, ec)) throw InputError(prefix + " (a directory)");
  // The whole file against its digest before HDF5 parses any of it (file_digest.hpp).
  FileDigest digest = verify_file_digest(path, rule);
  const htri_t is_h5 = H5Fis_hdf5(path.c_str());
  if (is_h5 == 0) throw InputError(prefix + " (no HDF5 signature)");
  if (is_h5 < 0) throw InputError(with_detail(prefix));
  Hid fapl = file_access_plist();
  const hid_t id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get());
  if (id < 0) throw InputError(with_detail(prefix));
  H5File f(id, path, false);
  f.file_bytes_ = static_cast<uint64_t>(std::filesystem::file_size(path, ec));
  f.file_digest_ = std::move(digest);
  return f;
}

void H5File::close() {
  if (id_ < 0) return;
  const hid_t id = std::exchange(id_, -1);
  const herr_t flushed = writable_ ? H5Fflush(id, H5F_SCOPE_LOCAL) : 0;
  const std::string detail = flushed < 0 ? hdf5_detail() : std::string();
  const herr_t closed = H5Fclose(id);
  if (flushed < 0 || closed < 0) {
    const std::string d = flushed < 0 ? detail : hdf5_detail();
    throw RuntimeError(path_ + ": cannot write HDF5 file" + (d.empty() ? "" : " (" + d + ")"));
  }
}

void H5File::require_writable(const std::string& what) const {
  if (id_ < 0) throw RuntimeError(path_ + ": " + what + ": file is closed");
  if (!writable_) throw RuntimeError(path_ + ": " + what + ": file is open read-only");
}

void H5File::fail_read(const std::string& name, const std::string& what) const {
  throw InputError(one_line(path_ + ": " + name + ": " + what));  // names may hold any byte
}

bool H5File::has(const std::string& name) const {
  if (id_ < 0) return false;
  const std::string n = normalise(name);
  if (n.empty()) return true;
  // H5Lexists needs every intermediate link to exist, so walk down one component at a time.
  size_t pos = 0;
  while (true) {
    const size_t slash = n.find('/', pos);
    const std::string prefix = n.substr(0, slash);
    if (H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      return false;
    }
    if (slash == std::string::npos) break;
    pos = slash + 1;
  }
  const htri_t exists = H5Oexists_by_name(id_, n.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  return exists > 0;
}

int64_t H5File::open_dataset(const std::string& name) const {
  if (id_ < 0) fail_read(name, "file is closed");
  if (!has(name)) fail_read(name, "no such dataset");
  const hid_t ds = H5Dopen2(id_, normalise(name).c_str(), H5P_DEFAULT);
  if (ds < 0) fail_read(name, with_detail("not a readable dataset"));
  return ds;
}

int64_t H5File::open_object(const std::string& name) const {
  if (id_ < 0) fail_read(name, "file is closed");
  const std::string n = normalise(name);
  if (!has(n)) fail_read(name.empty() ? "/" : name, "no such group or dataset");
  const hid_t obj = H5Oopen(id_, n.empty() ? "/" : n.c_str(), H5P_DEFAULT);
  if (obj < 0) fail_read(name, with_detail("cannot open"));
  return obj;
}

std::vector<size_t> H5File::shape(const std::string& name) const {
  Hid ds(open_dataset(name), H5Dclose);
  Hid space(H5Dget_space(ds.get()), H5Sclose);
  const int rank = space.ok() ? H5Sget_simple_extent_ndims(space.get()) : -1;
  if (rank < 0) fail_read(name, with_detail("unreadable dataspace"));
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  if (!writable_) {
    uint64_t n = 1;
    for (hsize_t d : dims) {
      if (d != 0 && n > file_bytes_ / d) n = file_bytes_ + 1;  // no overflow
      else n *= d;
    }
    if (n > file_bytes_) {
      std::string text;
      for (size_t i = 0; i < dims.size(); ++i) text += (i ? ", " : "") + std::to_string(dims[i]);
      fail_read(name, "claims shape [" + text + "], more elements than the file's " +
                          std::to_string(file_bytes_) + " bytes (corrupt file)");
    }
  }
  return std::vector<size_t>(dims.begin(), dims.end());
}

size_t H5File::size(const std::string& name) const {
  size_t n = 1;
  for (size_t d : shape(name)) n *= d;
  return n;
}

std::string H5File::type_name(const std::string& name) const {
  Hid obj(open_object(name), H5Oclose);
  H5O_info_t info;
  if (H5Oget_info(obj.get(), &info) < 0) fail_read(name, with_detail("cannot inspect"));
  if (info.type == H5O_TYPE_GROUP) return "group";
  if (info.type != H5O_TYPE_DATASET) return "object type " + std::to_string(int(info.type));
  Hid type(H5Dget_type(obj.get()), H5Tclose);
  if (!type.ok()) fail_read(name, with_detail("unreadable type"));
  return describe_type(type.get());
}

const std::string* H5File::written_digest(const std::string& name) const {
  const auto it = written_digests_.find(normalise(name));
  return it == written_digests_.end() ? nullptr : &it->second;
}

std::vector<std::string> H5File::children(const std::string& group) const {
  const std::string n = normalise(group);
  Hid obj(open_object(n), H5Oclose);
  H5O_info_t info;
  if (H5Oget_info(obj.get(), &info) < 0 || info.type != H5O_TYPE_GROUP) {
    H5Eclear2(H5E_DEFAULT);
    fail_read(n.empty() ? "/" : n, "not a group");
  }
  std::vector<std::string> names;
  auto collect = [](hid_t, const char* child, const H5L_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->emplace_back(child);
    return 0;
  };
  hsize_t idx = 0;
  if (H5Literate(obj.get(), H5_INDEX_NAME, H5_ITER_INC, &idx, collect, &names) < 0) {
    fail_read(n.empty() ? "/" : n, with_detail("cannot list group"));
  }
  return names;
}

void H5File::write_numeric(const std::string& name, const void* data,
                           const std::vector<size_t>& shape, Kind kind) {
  require_writable(name);
  const std::string n = normalise(name);
  if (n.empty()) throw RuntimeError(path_ + ": a dataset needs a name");
  const int k = static_cast<int>(kind);
  std::vector<hsize_t> dims(shape.begin(), shape.end());
  size_t count = 1;
  for (size_t d : shape) count *= d;
  Hid space(shape.empty() ? H5Screate(H5S_SCALAR)
                          : H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr),
            H5Sclose);
  if (!space.ok()) throw RuntimeError(with_detail(path_ + ": " + n + ": bad shape"));
  if (H5Lexists(id_, n.c_str(), H5P_DEFAULT) > 0) H5Ldelete(id_, n.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  make_parents(id_, n);
  // Contiguous layout, no fill pass: the one H5Dwrite below is the only write of the data.
  Hid dcpl = untimed(H5P_DATASET_CREATE);
  H5Pset_fill_time(dcpl.get(), H5D_FILL_TIME_NEVER);
  Hid ds(H5Dcreate2(id_, n.c_str(), file_type(k), space.get(), H5P_DEFAULT, dcpl.get(),
                    H5P_DEFAULT),
         H5Dclose);
  if (!ds.ok()) throw RuntimeError(with_detail(path_ + ": " + n + ": cannot create dataset"));
  if (count > 0 &&
      H5Dwrite(ds.get(), memory_type(k), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
    throw RuntimeError(with_detail(path_ + ": " + n + ": cannot write dataset"));
  }
  written_digests_[n] = record_digest(n, kind_name(k), shape, data, count * kind_bytes(k));
}

void H5File::read_numeric(const std::string& name, void* out, size_t n, Kind kind) const {
  const int k = static_cast<int>(kind);
  Hid ds(open_dataset(name), H5Dclose);
  Hid type(H5Dget_type(ds.get()), H5Tclose);
  if (!type.ok()) fail_read(name, with_detail("unreadable type"));
  if (!type_matches(type.get(), k)) {
    fail_read(name, std::string("expected ") + kind_name(k) + ", found " +
                        describe_type(type.get()));
  }
  Hid space(H5Dget_space(ds.get()), H5Sclose);
  if (!space.ok()) fail_read(name, with_detail("unreadable dataspace"));
  const size_t stored = element_count(space.get());
  if (stored != n) {
    fail_read(name, "expected " + std::to_string(n) + " elements, found " +
                        std::to_string(stored));
  }
  if (n > 0 && H5Dread(ds.get(), memory_type(k), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) {
    fail_read(name, with_detail("cannot read data (corrupt file?)"));
  }
}

void H5File::write(const std::string& name, const float* data, const std::vector<size_t>& shape) {
  write_numeric(name, data, shape, Kind::kFloat32);
}
void H5File::write(const std::string& name, const double* data,
                   const std::vector<size_t>& shape) {
  write_numeric(name, data, shape, Kind::kFloat64);
}
void H5File::write(const std::string& name, const int64_t* data,
                   const std::vector<size_t>& shape) {
  write_numeric(name, data, shape, Kind::kInt64);
}
void H5File::write(const std::string& name, const uint64_t* data,
                   const std::vector<size_t>& shape) {
  write_numeric(name, data, shape, Kind::kUint64);
}

void H5File::read(const std::string& name, float* out, size_t n) const {
  read_numeric(name, out, n, Kind::kFloat32);
}
void H5File::read(const std::string& name, double* out, size_t n) const {
  read_numeric(name, out, n, Kind::kFloat64);
}
void H5File::read(const std::string& name, int64_t* out, size_t n) const {
  read_numeric(name, out, n, Kind::kInt64);
}
void H5File::read(const std::string& name, uint64_t* out, size_t n) const {
  read_numeric(name, out, n, Kind::kUint64);
}

std::vector<float> H5File::read_floats(const std::string& name) const {
  std::vector<float> v(size(name));
  read(name, v.data(), v.size());
  return v;
}
std::vector<double> H5File::read_doubles(const std::string& name) const {
  std::vector<double> v(size(name));
  read(name, v.data(), v.size());
  return v;
}
std::vector<int64_t> H5File::read_int64s(const std::string& name) const {
  std::vector<int64_t> v(size(name));
  read(name, v.data(), v.size());
  return v;
}
std::vector<uint64_t> H5File::read_uint64s(const std::string& name) const {
  std::vector<uint64_t> v(size(name));
  read(name, v.data(), v.size());
  return v;
}

double H5File::read_double(const std::string& name) const {
  double v = 0;
  read(name, &v, 1);
  return v;
}

int64_t H5File::read_int64(const std::string& name) const {
  int64_t v = 0;
  read(name, &v, 1);
  return v;
}

void H5File::write_string(const std::string& name, const std::string& value) {
  require_writable(name);
  const std::string n = normalise(name);
  if (n.empty()) throw RuntimeError(path_ + ": a dataset needs a name");
  Hid type = string_type(value);
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  if (H5Lexists(id_, n.c_str(), H5P_DEFAULT) > 0) H5Ldelete(id_, n.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  make_parents(id_, n);
  Hid dcpl = untimed(H5P_DATASET_CREATE);
  Hid ds(H5Dcreate2(id_, n.c_str(), type.get(), space.get(), H5P_DEFAULT, dcpl.get(),
                    H5P_DEFAULT),
         H5Dclose);
  if (!ds.ok()) throw RuntimeError(with_detail(path_ + ": " + n + ": cannot create dataset"));
  const char zero = '\0';
  const void* buf = value.empty() ? static_cast<const void*>(&zero) : value.data();
  if (H5Dwrite(ds.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
    throw RuntimeError(with_detail(path_ + ": " + n + ": cannot write dataset"));
  }
  const std::string as_read(value.c_str());  // read_string stops at the first NUL
  written_digests_[n] = record_digest(n, "string", {}, as_read.data(), as_read.size());
}

std::string H5File::read_string(const std::string& name) const {
  Hid ds(open_dataset(name), H5Dclose);
  Hid type(H5Dget_type(ds.get()), H5Tclose);
  Hid space(H5Dget_space(ds.get()), H5Sclose);
  if (!type.ok() || !space.ok()) fail_read(name, with_detail("unreadable dataset"));
  if (H5Tget_class(type.get()) != H5T_STRING) {
    fail_read(name, "expected a string, found " + describe_type(type.get()));
  }
  if (element_count(space.get()) != 1) fail_read(name, "expected a single string");
  if (!writable_ && H5Tget_size(type.get()) > file_bytes_)
    fail_read(name, "claims a string longer than the file (corrupt file)");
  std::string out;
  auto reader = [&](hid_t mem, void* buf) {
    return H5Dread(ds.get(), mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf);
  };
  if (!read_string_value(type.get(), reader, &out)) {
    fail_read(name, with_detail("cannot read string"));
  }
  return out;
}

void H5File::set_attribute(const std::string& object, const std::string& key,
                           const std::string& value) {
  require_writable(object + "@" + key);
  Hid obj(open_object(object), H5Oclose);
  if (H5Aexists(obj.get(), key.c_str()) > 0) H5Adelete(obj.get(), key.c_str());
  Hid type = string_type(value);
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid attr(H5Acreate2(obj.get(), key.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT),
           H5Aclose);
  const char zero = '\0';
  const void* buf = value.empty() ? static_cast<const void*>(&zero) : value.data();
  if (!attr.ok() || H5Awrite(attr.get(), type.get(), buf) < 0) {
    throw RuntimeError(with_detail(path_ + ": " + object + "@" + key + ": cannot write attribute"));
  }
}

void H5File::set_attribute(const std::string& object, const std::string& key, int64_t value) {
  require_writable(object + "@" + key);
  Hid obj(open_object(object), H5Oclose);
  if (H5Aexists(obj.get(), key.c_str()) > 0) H5Adelete(obj.get(), key.c_str());
  Hid space(H5Screate(H5S_SCALAR), H5Sclose);
  Hid attr(H5Acreate2(obj.get(), key.c_str(), H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                      H5P_DEFAULT),
           H5Aclose);
  if (!attr.ok() || H5Awrite(attr.get(), H5T_NATIVE_INT64, &value) < 0) {
    throw RuntimeError(with_detail(path_ + ": " + object + "@" + key + ": cannot write attribute"));
  }
}

bool H5File::has_attribute(const std::string& object, const std::string& key) const {
  if (!has(object)) return false;
  Hid obj(open_object(object), H5Oclose);
  const htri_t e = H5Aexists(obj.get(), key.c_str());
  H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

void H5File::read_scalar_attribute(const std::string& object, const std::string& key,
                                   int type_class, const std::string& noun,
                                   const std::function<bool(int64_t, int64_t)>& read) const {
  const std::string where = (normalise(object).empty() ? "/" : object) + "@" + key;
  if (!has_attribute(object, key)) fail_read(where, "no such attribute");
  Hid obj(open_object(object), H5Oclose);
  Hid attr(H5Aopen(obj.get(), key.c_str(), H5P_DEFAULT), H5Aclose);
  Hid type(attr.ok() ? H5Aget_type(attr.get()) : -1, H5Tclose);
  Hid space(attr.ok() ? H5Aget_space(attr.get()) : -1, H5Sclose);
  if (!type.ok() || !space.ok()) fail_read(where, with_detail("unreadable attribute"));
  const std::string article = noun[0] == 'i' ? "an " : "a ";
  if (H5Tget_class(type.get()) != type_class) {
    fail_read(where, "expected " + article + noun + ", found " + describe_type(type.get()));
  }
  if (element_count(space.get()) != 1) fail_read(where, "expected a single " + noun);
  if (!read(attr.get(), type.get())) fail_read(where, with_detail("cannot read attribute"));
}

std::string H5File::attribute(const std::string& object, const std::string& key) const {
  std::string out;
  read_scalar_attribute(object, key, H5T_STRING, "string", [&](int64_t attr, int64_t type) {
    if (!writable_ && H5Tget_size(type) > file_bytes_) return false;  // corrupt: no allocation
    auto reader = [&](hid_t mem, void* buf) { return H5Aread(attr, mem, buf); };
    return read_string_value(type, reader, &out);
  });
  return out;
}

int64_t H5File::attribute_int(const std::string& object, const std::string& key) const {
  int64_t v = 0;
  // Any integer width is accepted (h5py and other tools write their own); HDF5 converts.
  read_scalar_attribute(object, key, H5T_INTEGER, "integer", [&](int64_t attr, int64_t) {
    return H5Aread(attr, H5T_NATIVE_INT64, &v) >= 0;
  });
  return v;
}

AtomicH5Writer::AtomicH5Writer(std::string path)
    : path_(std::move(path)),
      temp_path_(path_ + ".tmp-" + std::to_string(static_cast<long>(::getpid()))),
      file_(H5File::create(temp_path_, kUserBlockBytes)) {}

AtomicH5Writer::~AtomicH5Writer() {
  if (committed_) return;
  try {
    file_.close();
  } catch (...) {  // the temporary is removed either way
  }
  std::remove(temp_path_.c_str());
}

void AtomicH5Writer::commit() {
  if (committed_) return;
  try {
    file_.close();
    seal_file_digest(temp_path_);  // after HDF5 let go of the file, before it gets its name
  } catch (...) {
    std::remove(temp_path_.c_str());
    committed_ = true;  // nothing left to clean up
    throw;
  }
  if (std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(temp_path_.c_str());
    committed_ = true;
    throw RuntimeError(path_ + ": cannot rename " + temp_path_ + " over it (" + why + ")");
  }
  committed_ = true;
}

}  // namespace cdds::io
