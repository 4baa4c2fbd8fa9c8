// The whole-file digest of actor.h5 in its HDF5 user block (docs/formats.md, "File digest"):
// save_actor writes the documented layout; a changed, cut or extended file is refused by
// load_actor and the C API with one line naming the file, before HDF5 reads it (a file whose
// HDF5 part is garbage gets the digest's message, not HDF5's); a file without a digest loads
// with a warning unless a digest is required (LoadOptions, CDDS_POLICY_REQUIRE_DIGEST,
// io::require_file_digests); and the fuzzer's heap overflow inside HDF5 1.10.8
// (data/hdf5_attribute_heap_overflow.h5, docs/results.md "Fuzzing") is refused without HDF5
// parsing it, which tools/test_sanitize.sh checks under ASan.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "cdds/deploy/actor_model.hpp"
#include "cdds/deploy/cdds_policy.h"
#include "cdds/deploy/policy.hpp"
#include "cdds/io/file_digest.hpp"
#include "cdds/io/h5_file.hpp"
#include "cdds/io/sha256.hpp"
#include "random_actor.hpp"
#include "support/h5_tamper.hpp"

namespace fs = std::filesystem;
using cdds::InputError;
using namespace cdds::deploy;

namespace {

const std::string kFinding =
    std::string(CDDS_SOURCE_DIR) + "/tests/deploy/data/hdf5_attribute_heap_overflow.h5";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void spit(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

class FileDigestTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cdds_file_digest_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    PolicyMeta meta;
    meta.guard.horizon = 0.2;
    model_ = cdds::deploy::testing::random_actor({25, 16, 8, 2}, {"relu", "relu", "tanh"}, 5, meta);
    path_ = (dir_ / "actor.h5").string();
    save_actor(path_, model_);
  }
  void TearDown() override {
    cdds::io::require_file_digests(false);
    fs::remove_all(dir_);
  }

  // load_actor's and the C API's messages for `path`; fails the test if either loads.
  std::string load_error(const std::string& path, bool require = false) const {
    std::string msg;
    try {
      LoadOptions options;
      options.require_digest = require;
      load_actor(path, options);
      ADD_FAILURE() << path << " loaded";
    } catch (const InputError& e) {
      msg = e.what();
    }
    char err[512] = "untouched";
    cdds_policy* p =
        cdds_policy_load_flags(path.c_str(), require ? CDDS_POLICY_REQUIRE_DIGEST : 0, err, sizeof err);
    EXPECT_EQ(p, nullptr);
    cdds_policy_free(p);
    EXPECT_EQ(msg, err);
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    EXPECT_EQ(msg.rfind(path + ": ", 0), 0u) << msg;
    return msg;
  }
  void expect_digest_refusal(const std::string& path, const std::string& what) const {
    const std::string msg = load_error(path);
    EXPECT_EQ(msg.rfind(path + ": file digest: ", 0), 0u) << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << msg;
    EXPECT_NE(msg.find("refused before HDF5 read it"), std::string::npos) << msg;
  }

  fs::path dir_;
  std::string path_;
  ActorModel model_;
};

TEST_F(FileDigestTest, TheUserBlockHoldsTheDocumentedDigest) {
  const std::string bytes = slurp(path_);
  ASSERT_GT(bytes.size(), 512u);
  // docs/formats.md: "cdds-digest 1 sha256 <hex> bytes <20 digits>\n", NULs to byte 512, over
  // everything after byte 512 (tail -c +513 FILE | sha256sum).
  const std::string hex = cdds::io::sha256_hex(bytes.substr(512));
  char count[32];
  std::snprintf(count, sizeof count, "%020zu", bytes.size() - 512);
  const std::string line = "cdds-digest 1 sha256 " + hex + " bytes " + count + "\n";
  EXPECT_EQ(line.size(), 113u);
  EXPECT_EQ(bytes.substr(0, line.size()), line);
  EXPECT_EQ(bytes.substr(line.size(), 512 - line.size()), std::string(512 - line.size(), '\0'));
  EXPECT_EQ(bytes.compare(512, 8, "\x89HDF\r\n\x1a\n"), 0);  // the superblock after it
  const ActorModel back = load_actor(path_);
  EXPECT_EQ(back.file_sha256, hex);
  EXPECT_EQ(back.W[1], model_.W[1]);
  char err[256];
  cdds_policy* p = cdds_policy_load_flags(path_.c_str(), CDDS_POLICY_REQUIRE_DIGEST, err, sizeof err);
  ASSERT_NE(p, nullptr) << err;
  EXPECT_EQ(cdds_policy_digest_verified(p), 1);
  cdds_policy_free(p);
  // The same model written again is the same bytes, digest included.
  save_actor((dir_ / "again.h5").string(), back);
  EXPECT_EQ(slurp((dir_ / "again.h5").string()), bytes);
}

TEST_F(FileDigestTest, AChangedByteAnywhereIsRefusedBeforeHdf5) {
  const std::string good = slurp(path_);
  // A weight's lowest mantissa bit, the superblock, a padding byte of the user block, a hex
  // digit of the digest itself: each one line naming the file's digest.
  const uint64_t weight = cdds::test::dataset_offset(path_, "actor/layer1/W") + 4 * 3;
  for (const uint64_t at : {weight, uint64_t{512 + 9}, uint64_t{good.size() - 1}}) {
    spit(path_, good);
    cdds::test::xor_byte(path_, at, 0x01);
    expect_digest_refusal(path_, "the file's SHA-256 does not match its digest");
  }
  spit(path_, good);
  cdds::test::xor_byte(path_, 300, 0x20);
  expect_digest_refusal(path_, "byte 300 of the user block is not NUL");
  spit(path_, good);
  cdds::test::xor_byte(path_, 30, 0x01);  // a hex digit of the stored digest: '0'..'f' +- 1
  const std::string msg = load_error(path_);
  EXPECT_EQ(msg.rfind(path_ + ": file digest: ", 0), 0u) << msg;
  // Cut short or extended: the count says which.
  spit(path_, good.substr(0, good.size() - 100));
  expect_digest_refusal(path_, "the file holds " + std::to_string(good.size() - 612));
  spit(path_, good + "x");
  expect_digest_refusal(path_, "(truncated or extended)");
  spit(path_, good.substr(0, 200));
  expect_digest_refusal(path_, "shorter than its user block");
  // HDF5 never saw these: garbage after the digest header is the digest's refusal, not HDF5's
  // "not a readable HDF5 file".
  spit(path_, good.substr(0, 512) + std::string(good.size() - 512, '\x5a'));
  expect_digest_refusal(path_, "does not match its digest");
}

TEST_F(FileDigestTest, AFileWithoutADigestLoadsWithAWarningUnlessOneIsRequired) {
  cdds::test::strip_file_digest(path_);  // the user block all NUL, as before digests
  ::testing::internal::CaptureStderr();
  const ActorModel a = load_actor(path_);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(a.file_sha256, "");
  EXPECT_EQ(a.content_sha256.size(), 64u);  // the checksums behind it still verified
  EXPECT_EQ(a.W[0], model_.W[0]);
  EXPECT_NE(err.find("cdds: warning: " + path_ + ": no file digest (written before cdds wrote "
                     "them), read by HDF5 unverified"),
            std::string::npos)
      << err;
  char cerr[256];
  cdds_policy* p = cdds_policy_load(path_.c_str(), cerr, sizeof cerr);
  ASSERT_NE(p, nullptr) << cerr;
  EXPECT_EQ(cdds_policy_digest_verified(p), 0);
  cdds_policy_free(p);
  // Required: refused, by the option, the C flag and the process-wide switch alike.
  EXPECT_NE(load_error(path_, true).find(": no file digest (written before cdds wrote them, or "
                                         "not by cdds); refused before HDF5 read it"),
            std::string::npos);
  cdds::io::require_file_digests(true);
  EXPECT_THROW(load_actor(path_), InputError);
  EXPECT_THROW(Policy::load(path_), InputError);
  cdds::io::require_file_digests(false);
  // Written again, it has one.
  save_actor(path_, a);
  EXPECT_EQ(load_actor(path_, LoadOptions{true}).file_sha256.size(), 64u);
  // Unknown C flags are refused.
  EXPECT_EQ(cdds_policy_load_flags(path_.c_str(), 2u, cerr, sizeof cerr), nullptr);
  EXPECT_NE(std::string(cerr).find("unknown flags 2"), std::string::npos) << cerr;
}

TEST_F(FileDigestTest, AMalformedOrNewerHeaderIsRefused) {
  const std::string good = slurp(path_);
  std::string bad = good;
  bad[12] = '2';  // "cdds-digest 2 ..."
  spit(path_, bad);
  expect_digest_refusal(path_, "version 2, this cdds reads version 1");
  bad = good;
  bad[18] = 'X';  // "sha2X6"
  spit(path_, bad);
  expect_digest_refusal(path_, "does not hold the layout of docs/formats.md");
}

// HDF5's own tools read past the user block by themselves (docs/formats.md; README: h5dump).
TEST_F(FileDigestTest, H5dumpReadsAFileWithItsDigest) {
  if (std::system("command -v h5dump > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "h5dump not installed (hdf5-tools, tools/install-deps.sh)";
  const std::string out = (dir_ / "dump.txt").string();
  ASSERT_EQ(std::system(("h5dump -B -d meta/guard_horizon " + path_ + " > " + out + " 2>&1").c_str()), 0)
      << slurp(out);
  const std::string dump = slurp(out);
  EXPECT_NE(dump.find("USERBLOCK_SIZE 512"), std::string::npos) << dump;
  EXPECT_NE(dump.find("(0): 0.2"), std::string::npos) << dump;
}

// The open finding of fuzz_actor_file (docs/results.md, "Fuzzing", 8): HDF5 1.10.8 reads 64
// bytes past a heap buffer on this file. It has no digest: a required digest refuses it before
// HDF5 opens it; behind a digest that does not match (a sealed file corrupted into it) it is
// refused even when a digest is not required. Under ASan (tools/test_sanitize.sh) any HDF5
// parse of it would be a heap-buffer-overflow report.
TEST_F(FileDigestTest, TheHdf5HeapOverflowFindingIsRefusedBeforeHdf5ReadsIt) {
  ASSERT_TRUE(fs::exists(kFinding));
  const std::string msg = load_error(kFinding, true);
  EXPECT_NE(msg.find("no file digest"), std::string::npos) << msg;
  EXPECT_THROW(cdds::io::H5File::open_read(kFinding, cdds::io::DigestRule::kRequire), InputError);
  // The finding's bytes after the user block of an actor whose digest they do not match.
  const std::string finding = slurp(kFinding);
  const std::string other = cdds::io::sha256_hex(slurp(path_));
  spit(path_, cdds::io::digest_header(other, finding.size()) + finding);
  expect_digest_refusal(path_, "does not match its digest");
}

}  // namespace
