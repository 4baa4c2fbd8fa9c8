// Shared by the libFuzzer targets of tests/fuzz: how an input is cut into a document and
// `--set` overrides, and the contract every target checks. Bad input must be a cdds::InputError
// of one line (the command line prints it and exits 2); any other exception, a message of
// several lines, a crash, a hang or a sanitizer report is a finding.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <vector>

#include "cdds/core/error.hpp"

namespace cdds::fuzz {

// Reads n bytes of a binary input into out, zero-filled past its end (the targets that read
// raw numbers rather than a document).
inline void take(const uint8_t*& data, size_t& size, void* out, size_t n) {
  if (n == 0) return;  // out may be an empty vector's null data()
  const size_t k = n < size ? n : size;
  std::memset(out, 0, n);
  if (k > 0) std::memcpy(out, data, k);
  data += k;
  size -= k;
}

// "<document>\n%%\n<override>\n<override>...": the text before the first "\n%%\n" line is the
// document, each line after it one "key.path=value" override.
struct DocumentAndOverrides {
  std::string document;
  std::vector<std::string> overrides;
};

inline DocumentAndOverrides split_input(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  DocumentAndOverrides out;
  const size_t cut = text.find("\n%%\n");
  out.document = text.substr(0, cut);
  if (cut == std::string::npos) return out;
  size_t at = cut + 4;
  while (at <= text.size()) {
    const size_t end = std::min(text.find('\n', at), text.size());
    if (end > at) out.overrides.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

// Fails the run (a finding) when an InputError's message is not one line.
inline void check_message(const cdds::InputError& e) {
  const std::string m = e.what();
  if (m.empty() || m.find('\n') != std::string::npos) {
    std::fprintf(stderr, "fuzz: InputError message is not one line: [%s]\n", m.c_str());
    std::abort();
  }
}

// Writes `size` bytes to a file of this process (for loaders that take a path) and returns it.
inline std::string write_temp(const uint8_t* data, size_t size, const char* suffix) {
  static const std::string path = [&] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir ? dir : "/tmp") + "/cdds_fuzz_" + std::to_string(::getpid()) + suffix;
  }();
  FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

}  // namespace cdds::fuzz
