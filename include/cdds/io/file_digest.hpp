// The whole-file digest of cdds's HDF5 files (actor.h5, checkpoint.h5; docs/formats.md,
// "Checksums", "File digest"): a SHA-256 of everything after the file's 512-byte HDF5 user
// block, written into that user block, where HDF5 does not look (HDF5 starts reading at the
// superblock after it; h5dump and h5py read such files as they read any other). It is checked
// with plain reads before the first HDF5 call on the file, so that libhdf5 never parses a file
// that changed after cdds wrote it. The per-dataset checksums (h5_checksum.hpp) stay behind it.
//
// A digest is not a signature: it catches a bad disk, a bad copy or an edit, not a file crafted
// together with a matching digest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace cdds::io {

// Bytes of the HDF5 user block cdds writes (H5Pset_userblock: a power of two, at least 512).
inline constexpr size_t kUserBlockBytes = 512;
// The first bytes of a user block holding a cdds digest.
inline constexpr const char* kDigestMagic = "cdds-digest ";
inline constexpr int kDigestVersion = 1;

// What a loader does with a file that has no digest (written before cdds wrote them).
enum class DigestRule {
  kAllowAbsent,  // loads it (the loader warns): files of before keep working
  kRequire,      // refuses it before HDF5 reads it (`--require-digest`, CDDS_POLICY_REQUIRE_DIGEST)
};

struct FileDigest {
  bool present = false;  // false: no digest in the file (its first bytes are not kDigestMagic)
  std::string sha256;    // the verified digest, 64 lower-case hex digits ("" when absent)
  uint64_t bytes = 0;    // bytes the digest covers (the file's size less kUserBlockBytes)
};

// The user block's text for a digest of `bytes` bytes: one line
// "cdds-digest 1 sha256 <64 hex> bytes <20 decimal digits>\n" (113 bytes), NUL padded to
// kUserBlockBytes.
std::string digest_header(const std::string& sha256_hex, uint64_t bytes);

// Reads `path` with plain file reads (no HDF5) and checks its digest. A file whose first bytes
// are kDigestMagic must hold exactly digest_header's layout and match it: otherwise an
// InputError "<path>: file digest: <what>; refused before HDF5 read it". A file without a
// digest returns present = false, or with DigestRule::kRequire (or require_file_digests(true))
// is an InputError "<path>: no file digest (...)". A missing or unreadable file is an InputError.
FileDigest verify_file_digest(const std::string& path, DigestRule rule);

// Writes the digest of everything after the first kUserBlockBytes of `path` into them: call on
// a closed HDF5 file created with a user block of kUserBlockBytes (H5File::create). RuntimeError
// if the file cannot be read or written. Returns the digest.
std::string seal_file_digest(const std::string& path);

// A process-wide kRequire for every verify_file_digest (the command line's `--require-digest`).
void require_file_digests(bool on);
bool file_digests_required();

}  // namespace cdds::io
