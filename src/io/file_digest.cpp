#include "cdds/io/file_digest.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

#include "cdds/core/error.hpp"
#include "cdds/io/sha256.hpp"

namespace cdds::io {

namespace {

std::atomic<bool> g_require{false};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// SHA-256 (hex) of the bytes of `f` from its current position to its end; *bytes their count.
// False on a read error.
bool hash_rest(std::FILE* f, std::string* hex, uint64_t* bytes) {
  Sha256 h;
  std::vector<unsigned char> buf(1 << 16);
  *bytes = 0;
  while (true) {
    const size_t n = std::fread(buf.data(), 1, buf.size(), f);
    h.update(buf.data(), n);
    *bytes += n;
    if (n < buf.size()) break;
  }
  if (std::ferror(f)) return false;
  *hex = h.hex_digest();
  return true;
}

bool is_hex(const std::string& s) {
  for (char c : s) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  }
  return true;
}

bool is_decimal(const std::string& s) {
  for (char c : s) {
    if (c < '0' || c > '9') return false;
  }
  return !s.empty();
}

}  // namespace

std::string digest_header(const std::string& sha256_hex, uint64_t bytes) {
  char count[32];
  std::snprintf(count, sizeof count, "%020llu", static_cast<unsigned long long>(bytes));
  std::string line = std::string(kDigestMagic) + std::to_string(kDigestVersion) + " sha256 " +
                     sha256_hex + " bytes " + count + "\n";
  line.resize(kUserBlockBytes, '\0');
  return line;
}

FileDigest verify_file_digest(const std::string& path, DigestRule rule) {
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
  std::string block(kUserBlockBytes, '\0');
  const size_t got = std::fread(block.data(), 1, block.size(), f.get());
  if (std::ferror(f.get())) throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
  block.resize(got);
  const std::string magic = kDigestMagic;
  const std::string refused = "; refused before HDF5 read it";
  if (block.compare(0, magic.size(), magic) != 0) {
    if (rule == DigestRule::kRequire || file_digests_required()) {
      throw InputError(path + ": no file digest (written before cdds wrote them, or not by cdds)" +
                       refused + " (--require-digest); cdds writes one into every file it writes "
                       "(an actor again: cdds export --actor IN.h5 --out OUT.h5)");
    }
    return FileDigest{};
  }
  // "cdds-digest 1 sha256 <64 hex> bytes <20 digits>\n", then NULs.
  const std::string bad = path + ": file digest: ";
  if (got < kUserBlockBytes)
    throw InputError(bad + "the file is " + std::to_string(got) +
                     " bytes, shorter than its user block (truncated)" + refused);
  const std::string version = std::to_string(kDigestVersion);
  const size_t line_end = block.find('\n');
  const std::string line = block.substr(0, line_end);
  const std::string head = magic + version + " sha256 ";
  const size_t hex_at = head.size(), count_at = hex_at + 64 + 7;
  if (line_end == std::string::npos || line.size() != count_at + 20 ||
      line.compare(0, head.size(), head) != 0 || line.compare(hex_at + 64, 7, " bytes ") != 0 ||
      !is_hex(line.substr(hex_at, 64)) || !is_decimal(line.substr(count_at))) {
    const std::string other = line.substr(magic.size(), line.find(' ', magic.size()) - magic.size());
    if (line_end != std::string::npos && other != version && is_decimal(other))
      throw InputError(bad + "version " + other + ", this cdds reads version " + version + refused);
    throw InputError(bad + "the user block does not hold the layout of docs/formats.md "
                           "(\"File digest\")" + refused);
  }
  for (size_t i = line_end + 1; i < block.size(); ++i) {
    if (block[i] != '\0')
      throw InputError(bad + "byte " + std::to_string(i) +
                       " of the user block is not NUL (changed after the file was written)" +
                       refused);
  }
  FileDigest d;
  d.present = true;
  const std::string stored = line.substr(hex_at, 64);
  const unsigned long long claimed = std::stoull(line.substr(count_at));
  std::string actual;
  if (!hash_rest(f.get(), &actual, &d.bytes))
    throw InputError(path + ": cannot read (" + std::strerror(errno) + ")");
  if (d.bytes != claimed)
    throw InputError(bad + "covers " + std::to_string(claimed) + " bytes after the user block, " +
                     "the file holds " + std::to_string(d.bytes) + " (truncated or extended)" +
                     refused);
  if (actual != stored)
    throw InputError(bad + "the file's SHA-256 does not match its digest (changed after it was "
                           "written: corrupt or edited)" + refused);
  d.sha256 = actual;
  return d;
}

std::string seal_file_digest(const std::string& path) {
  File f(std::fopen(path.c_str(), "r+b"));
  if (!f) throw RuntimeError(path + ": cannot open to write its digest (" + std::strerror(errno) + ")");
  std::string hex;
  uint64_t bytes = 0;
  if (std::fseek(f.get(), static_cast<long>(kUserBlockBytes), SEEK_SET) != 0 ||
      !hash_rest(f.get(), &hex, &bytes)) {
    throw RuntimeError(path + ": cannot read it back to digest it (" + std::strerror(errno) + ")");
  }
  const std::string header = digest_header(hex, bytes);
  if (std::fseek(f.get(), 0, SEEK_SET) != 0 ||
      std::fwrite(header.data(), 1, header.size(), f.get()) != header.size() ||
      std::fflush(f.get()) != 0) {
    throw RuntimeError(path + ": cannot write its digest (" + std::strerror(errno) + ")");
  }
  if (std::fclose(f.release()) != 0)
    throw RuntimeError(path + ": cannot write its digest (" + std::strerror(errno) + ")");
  return hex;
}

void require_file_digests(bool on) { g_require = on; }
bool file_digests_required() { return g_require; }

}  // namespace cdds::io
