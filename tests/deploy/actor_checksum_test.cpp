// The checksums of actor.h5 (docs/formats.md, "Checksums"): a file as save_actor writes it
// verifies; one changed byte in a weight, a deployment setting or the guard's chair model, a
// shortened or removed dataset is refused with one line naming the file and the item, by
// load_actor and by the C API; a file written before checksums loads with one warning;
// weights beyond |w| <= kMaxAbsWeight are refused.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <limits>
#include <string>

#include "cdds/deploy/actor_model.hpp"
#include "cdds/deploy/cdds_policy.h"
#include "cdds/io/h5_checksum.hpp"
#include "cdds/io/h5_file.hpp"
#include "cdds/io/sha256.hpp"
#include "random_actor.hpp"
#include "support/h5_tamper.hpp"

namespace fs = std::filesystem;
using cdds::InputError;
using namespace cdds::deploy;

namespace {

class ActorChecksumTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cdds_actor_checksum_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    PolicyMeta meta;
    meta.guard.horizon = 0.2;
    meta.guard.margin = 0.03;
    meta.config_hash = "c0ffee";
    meta.git_revision = "0123456789ab";
    model_ = cdds::deploy::testing::random_actor({25, 16, 8, 2}, {"relu", "relu", "tanh"}, 3, meta);
    path_ = (dir_ / "actor.h5").string();
    save_actor(path_, model_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // load_actor's message for path_; fails the test if it loads.
  std::string load_error() const {
    try {
      load_actor(path_);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << path_ << " loaded without error";
    return "";
  }
  // The C API's message for path_; fails the test unless it returns NULL.
  std::string c_api_error() const {
    char err[512] = "untouched";
    cdds_policy* p = cdds_policy_load(path_.c_str(), err, sizeof err);
    EXPECT_EQ(p, nullptr);
    cdds_policy_free(p);
    return err;
  }
  // Expects load_actor and the C API to refuse path_ with one line naming it, `item` and `what`.
  void expect_refused(const std::string& item, const std::string& what) const {
    for (const std::string& msg : {load_error(), c_api_error()}) {
      EXPECT_EQ(msg.rfind(path_ + ": " + item + ": ", 0), 0u) << msg;
      EXPECT_NE(msg.find(what), std::string::npos) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }

  fs::path dir_;
  std::string path_;
  ActorModel model_;
};

TEST_F(ActorChecksumTest, WrittenFilesVerifyAndCarryTheirChecksum) {
  const ActorModel back = load_actor(path_);
  ASSERT_EQ(back.content_sha256.size(), 64u);
  const cdds::io::H5File f = cdds::io::H5File::open_read(path_);
  EXPECT_EQ(back.content_sha256, f.attribute("", "content_sha256"));
  EXPECT_EQ(cdds::io::verify_checksums(f).datasets, cdds::io::list_datasets(f).size());
  // The same content written again is the same checksum (no time stamps, a canonical record).
  save_actor((dir_ / "again.h5").string(), back);
  EXPECT_EQ(load_actor((dir_ / "again.h5").string()).content_sha256, back.content_sha256);
}

TEST_F(ActorChecksumTest, TheRecordIsTheDocumentedOne) {
  // docs/formats.md: SHA-256 of path NUL type NUL rank dims (uint64 LE) data (LE), by hand.
  std::string record = "meta/guard_margin";
  record.push_back('\0');
  record += "float64";
  record.push_back('\0');
  record.append(8, '\0');  // rank 0, no dimensions
  const double margin = 0.03;
  record.append(reinterpret_cast<const char*>(&margin), sizeof margin);
  const cdds::io::H5File f = cdds::io::H5File::open_read(path_);
  EXPECT_EQ(f.attribute("meta/guard_margin", "sha256"), cdds::io::sha256_hex(record));
  // The root: sha256sum's lines over every dataset, sorted by path.
  std::string manifest;
  for (const std::string& name : cdds::io::list_datasets(f))
    manifest += f.attribute(name, "sha256") + "  " + name + "\n";
  EXPECT_NE(manifest.find("  actor/layer0/W\n"), std::string::npos);
  EXPECT_EQ(f.attribute("", "content_sha256"), cdds::io::sha256_hex(manifest));
}

TEST_F(ActorChecksumTest, AChangedWeightIsRefused) {
  // The byte: the exponent of one float32 of layer1/W (-0.033 -> about -1e37) ...
  cdds::test::xor_dataset_byte(path_, "actor/layer1/W", 4 * 37 + 3, 0x40);
  expect_refused("actor/layer1/W", "content does not match its SHA-256");
  // ... and its lowest mantissa bit, a change no range check could see.
  save_actor(path_, model_);
  cdds::test::xor_dataset_byte(path_, "actor/layer1/W", 4 * 37, 0x01);
  expect_refused("actor/layer1/W", "content does not match its SHA-256");
}

TEST_F(ActorChecksumTest, AChangedDeploymentSettingIsRefused) {
  cdds::test::xor_dataset_byte(path_, "meta/guard_margin", 0, 0x01);  // 0.03 m -> 0.03 + 3e-18
  expect_refused("meta/guard_margin", "content does not match its SHA-256");
  save_actor(path_, model_);
  cdds::test::xor_dataset_byte(path_, "meta/arbitration_free_range", 7, 0x3f);  // 0 -> 3e-5 m
  expect_refused("meta/arbitration_free_range", "content does not match its SHA-256");
  save_actor(path_, model_);
  cdds::test::xor_dataset_byte(path_, "meta/guard_seen_only", 0, 0x01);  // 0 -> 1
  expect_refused("meta/guard_seen_only", "content does not match its SHA-256");
}

TEST_F(ActorChecksumTest, AChangedChairModelIsRefused) {
  cdds::test::xor_dataset_byte(path_, "meta/chair_width", 6, 0x01);  // 0.7 m -> 0.74 m
  expect_refused("meta/chair_width", "content does not match its SHA-256");
  save_actor(path_, model_);
  cdds::test::xor_dataset_byte(path_, "meta/motor_steps", 0, 0x02);  // 4 -> 6
  expect_refused("meta/motor_steps", "content does not match its SHA-256");
}

TEST_F(ActorChecksumTest, ATruncatedOrRemovedDatasetIsRefused) {
  // layer2/b one element short, its checksum attribute kept.
  cdds::test::shorten_float_dataset(path_, "actor/layer2/b");
  expect_refused("actor/layer2/b", "content does not match its SHA-256");
  // An optional item removed would otherwise load as its default.
  save_actor(path_, model_);
  cdds::test::remove_dataset(path_, "meta/guard_margin");
  expect_refused("/@content_sha256", "a dataset was removed or renamed");
  // The file cut short inside the data of its last dataset.
  save_actor(path_, model_);
  fs::resize_file(path_, cdds::test::dataset_offset(path_, "actor/layer1/W") + 10);
  const std::string msg = load_error();
  EXPECT_EQ(msg.rfind(path_ + ": ", 0), 0u) << msg;
}

TEST_F(ActorChecksumTest, AChangedChecksumAttributeIsRefused) {
  const std::string other(64, 'a');
  cdds::test::set_string_attribute(path_, "meta/v_max", "sha256", other);
  expect_refused("meta/v_max", "content does not match its SHA-256");
  save_actor(path_, model_);
  cdds::test::set_string_attribute(path_, "/", "content_sha256", other);
  expect_refused("/@content_sha256", "does not match the datasets' checksums");
}

TEST_F(ActorChecksumTest, AFileWithoutChecksumsLoadsWithOneWarning) {
  cdds::test::strip_checksums(path_);
  ::testing::internal::CaptureStderr();
  const ActorModel a = load_actor(path_);
  const ActorModel b = load_actor(path_);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(a.content_sha256, "");
  EXPECT_EQ(a.W[1], model_.W[1]);
  EXPECT_EQ(b.meta.guard.margin, model_.meta.guard.margin);
  // Written before checksums is written before file digests too: a warning for each, once.
  EXPECT_EQ(err, "cdds: warning: " + path_ +
                     ": no file digest (written before cdds wrote them), read by HDF5 "
                     "unverified; re-export it once: cdds export --actor " + path_ +
                     " --out NEW.h5\n"
                     "cdds: warning: " + path_ +
                     ": no content checksum (written before cdds checked them), loaded "
                     "unverified; re-export it once: cdds export --actor " + path_ +
                     " --out NEW.h5\n");
  // Written again, it verifies.
  save_actor(path_, a);
  EXPECT_EQ(load_actor(path_).content_sha256.size(), 64u);
}

TEST_F(ActorChecksumTest, PartlyStrippedChecksumsAreRefused) {
  // A dataset's checksum left while the root's is gone is not a file of before checksums.
  cdds::test::strip_checksums(path_);
  save_actor(path_, model_);
  {
    // Remove the root attribute only.
    const hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Adelete(f, "content_sha256");
    H5Fclose(f);
    cdds::test::reseal(path_);  // the checks behind the file digest
  }
  const std::string msg = load_error();
  EXPECT_NE(msg.find("/@content_sha256: missing, but"), std::string::npos) << msg;
}

TEST_F(ActorChecksumTest, WeightsBeyondTheLimitAreRefused) {
  ActorModel big = model_;
  big.W[1](2, 3) = -1.1e37f;
  try {
    save_actor(path_, big);
    ADD_FAILURE() << "saved";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("actor/layer1/W: holds -1.1e+37 at [2, 3], beyond |w| <= 10000"),
              std::string::npos)
        << e.what();
  }
  big = model_;
  big.b[0](4) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(validate_actor(big, "m"), InputError);
  big = model_;
  big.W[0](0, 0) = 9999.f;  // within the limit
  EXPECT_NO_THROW(validate_actor(big, "m"));
  // A file of before checksums with such a weight: the magnitude check still refuses it.
  save_actor(path_, model_);
  cdds::test::strip_checksums(path_);
  cdds::test::xor_dataset_byte(path_, "actor/layer1/W", 4 * 37 + 3, 0x40);
  ::testing::internal::CaptureStderr();
  const std::string msg = load_error();
  (void)::testing::internal::GetCapturedStderr();
  EXPECT_NE(msg.find("actor/layer1/W: holds "), std::string::npos) << msg;
  EXPECT_NE(msg.find("beyond |w| <= 10000"), std::string::npos) << msg;
}

}  // namespace

namespace {

// Found by tests/fuzz/fuzz_actor_file (docs/results.md, "Fuzzing"): a name in a corrupt file
// may hold any byte, a newline among them, and messages quoted it as it was.
TEST_F(ActorChecksumTest, ANameWithANewlineGivesAOneLineError) {
  {
    const hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t d = H5Dcreate2(f, "meta/two\nlines", H5T_IEEE_F64LE, space, H5P_DEFAULT,
                               H5P_DEFAULT, H5P_DEFAULT);
    const double x = 1;
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &x);
    H5Dclose(d);
    H5Sclose(space);
    H5Fclose(f);
    cdds::test::reseal(path_);
  }
  expect_refused("meta/two\\nlines", "no checksum (a dataset added after the file was written)");
}

// Found by fuzz_actor_file: a corrupt file whose group links to itself sent the dataset walk into
// endless recursion (a stack overflow). Such a file is refused with one line.
TEST_F(ActorChecksumTest, AGroupLinkedIntoItselfIsRefused) {
  {
    const hid_t f = H5Fopen(path_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(H5Lcreate_hard(f, "meta", f, "meta/loop", H5P_DEFAULT, H5P_DEFAULT), 0);
    H5Fclose(f);
    cdds::test::reseal(path_);
  }
  for (const std::string& msg : {load_error(), c_api_error()}) {
    EXPECT_EQ(msg.rfind(path_ + ": meta/loop/loop", 0), 0u) << msg;
    EXPECT_NE(msg.find("groups nested deeper than 8"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

}  // namespace
