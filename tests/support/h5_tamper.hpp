// Changes HDF5 files behind cdds's back, as a bad disk, a bad copy or a hand edit would: the
// file offset of a dataset's data, one byte changed there, a dataset replaced by a shorter
// copy that keeps its checksum attribute, a dataset removed, an attribute
// replaced, and checksums stripped (a file
// as cdds wrote it before checksums). HDF5's C API directly, not cdds's wrapper.
//
// The whole-file digest in the user block (cdds/io/file_digest.hpp) would catch every one of
// these changes before the checksums behind it: each helper below but xor_byte writes the
// digest again afterwards (reseal), as a tool that rewrote the file whole would, so that a test
// sees the checks behind the digest. xor_byte leaves it stale, as a bad disk would.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cdds/io/file_digest.hpp"

namespace cdds::test {

// Whether the file starts with a cdds digest (its user block).
inline bool has_file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(std::strlen(cdds::io::kDigestMagic), '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  return in && head == cdds::io::kDigestMagic;
}

// Writes the digest of a file that has one again, for its content as it is now.
inline void reseal(const std::string& path) {
  if (has_file_digest(path)) cdds::io::seal_file_digest(path);
}

// NULs over the user block: the file as cdds wrote it before digests (HDF5 reads it the same).
inline void strip_file_digest(const std::string& path) {
  std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
  const std::string zeros(cdds::io::kUserBlockBytes, '\0');
  if (has_file_digest(path)) io.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
}

// Where the (contiguous) data of dataset `name` starts in the file, in bytes.
inline uint64_t dataset_offset(const std::string& path, const std::string& name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  const haddr_t at = H5Dget_offset(d);
  H5Dclose(d);
  H5Fclose(f);
  if (at == HADDR_UNDEF) throw std::runtime_error(path + ": " + name + ": no contiguous data");
  return at;
}

// XORs byte `offset` of the file with `mask`.
inline void xor_byte(const std::string& path, uint64_t offset, uint8_t mask) {
  std::fstream io(path, std::ios::in | std::ios::out | std::ios::binary);
  io.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  io.get(c);
  io.seekp(static_cast<std::streamoff>(offset));
  io.put(static_cast<char>(static_cast<uint8_t>(c) ^ mask));
}

// XORs byte `byte` of the data of dataset `name` with `mask` (and reseals).
inline void xor_dataset_byte(const std::string& path, const std::string& name, uint64_t byte,
                             uint8_t mask) {
  xor_byte(path, dataset_offset(path, name) + byte, mask);
  reseal(path);
}

// Replaces the 1-D float32 dataset `name` by its first n - 1 elements, keeping its attributes
// (its `sha256` among them).
inline void shorten_float_dataset(const std::string& path, const std::string& name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  const hid_t space = H5Dget_space(d);
  const hsize_t n = static_cast<hsize_t>(H5Sget_simple_extent_npoints(space));
  std::vector<float> v(n);
  H5Dread(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  const hid_t attr = H5Aopen(d, "sha256", H5P_DEFAULT);
  const hid_t atype = H5Aget_type(attr);
  std::vector<char> digest(H5Tget_size(atype) + 1, '\0');
  H5Aread(attr, atype, digest.data());
  H5Aclose(attr);
  H5Sclose(space);
  H5Dclose(d);
  H5Ldelete(f, name.c_str(), H5P_DEFAULT);
  const hsize_t m = n - 1;
  const hid_t shorter = H5Screate_simple(1, &m, nullptr);
  d = H5Dcreate2(f, name.c_str(), H5T_IEEE_F32LE, shorter, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(d, "sha256", atype, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, atype, digest.data());
  H5Aclose(a);
  H5Sclose(scalar);
  H5Tclose(atype);
  H5Sclose(shorter);
  H5Dclose(d);
  H5Fclose(f);
  reseal(path);
}

// Unlinks dataset `name`.
inline void remove_dataset(const std::string& path, const std::string& name) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(f, name.c_str(), H5P_DEFAULT);
  H5Fclose(f);
  reseal(path);
}

// Sets string attribute `key` of `object` ("/" for the root) to `value` (fixed length).
inline void set_string_attribute(const std::string& path, const std::string& object,
                                 const std::string& key, const std::string& value) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t o = H5Oopen(f, object.c_str(), H5P_DEFAULT);
  if (H5Aexists(o, key.c_str()) > 0) H5Adelete(o, key.c_str());
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size());
  const hid_t scalar = H5Screate(H5S_SCALAR);
  const hid_t a = H5Acreate2(o, key.c_str(), type, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, type, value.data());
  H5Aclose(a);
  H5Sclose(scalar);
  H5Tclose(type);
  H5Oclose(o);
  H5Fclose(f);
  reseal(path);
}

// Deletes the root's `content_sha256` and every dataset's `sha256`, and the file digest.
inline void strip_checksums(const std::string& path) {
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  auto strip = [](hid_t root, const char* name, const H5O_info_t* info, void*) -> herr_t {
    if (info->type == H5O_TYPE_DATASET) {
      if (H5Aexists_by_name(root, name, "sha256", H5P_DEFAULT) > 0)
        H5Adelete_by_name(root, name, "sha256", H5P_DEFAULT);
    }
    return 0;
  };
  H5Ovisit2(f, H5_INDEX_NAME, H5_ITER_INC, strip, nullptr, H5O_INFO_BASIC);
  if (H5Aexists(f, "content_sha256") > 0) H5Adelete(f, "content_sha256");
  H5Fclose(f);
  strip_file_digest(path);
}

}  // namespace cdds::test
