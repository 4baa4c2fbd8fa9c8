// `cdds inspect` and the refusal of changed files on the command line: an actor and a
// checkpoint are described and verify (exit 0); a changed weight is refused by inspect, eval
// and export with exit 2 and one line naming the file and the dataset; a file written before
// checksums is inspected and re-exported with one warning, and the re-export verifies.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "cdds/deploy/actor_model.hpp"
#include "cdds/rl/td3.hpp"
#include "cdds/train/checkpoint.hpp"
#include "deploy/random_actor.hpp"
#include "support/h5_tamper.hpp"
#include "support/run_command.hpp"

namespace fs = std::filesystem;
using cdds::test::run_cdds;

namespace {

class InspectCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = cdds::test::fresh_dir("inspect_cli_" + std::to_string(::getpid()) + "_" +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    cdds::deploy::PolicyMeta meta;
    meta.guard.horizon = 0.2;
    meta.guard.margin = 0.04;
    meta.config_hash = "c0ffee";
    meta.git_revision = "0123456789ab";
    model_ = cdds::deploy::testing::random_actor({25, 16, 8, 2}, {"relu", "relu", "tanh"}, 3, meta);
    actor_ = (dir_ / "actor.h5").string();
    cdds::deploy::save_actor(actor_, model_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string actor_;
  cdds::deploy::ActorModel model_;
};

TEST_F(InspectCliTest, AnActorIsDescribedAndVerifies) {
  const auto r = run_cdds("inspect " + actor_);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const std::string sum = cdds::deploy::load_actor(actor_).content_sha256;
  for (const std::string& want : std::vector<std::string>{
           actor_ + ": exported actor (cdds-actor, format version 1)",
        "layers: 25 -> 16 -> 8 -> 2 (relu,relu,tanh)", "actor/layer1/W",
        "float32 [8, 16]", "guard_margin", "0.04", "chair_width", "config_hash: \"c0ffee\"",
        "git_revision: \"0123456789ab\"", "content_sha256: " + sum, "verifies: yes"}) {
    EXPECT_NE(r.output.find(want), std::string::npos) << want << "\n" << r.output;
  }
}

TEST_F(InspectCliTest, AChangedWeightIsExitTwoEverywhere) {
  cdds::test::xor_dataset_byte(actor_, "actor/layer1/W", 4 * 37, 0x01);
  const std::string error = "cdds: error: " + actor_ +
                            ": actor/layer1/W: content does not match its SHA-256";
  const auto inspect = run_cdds("inspect " + actor_);
  EXPECT_EQ(inspect.exit_code, 2) << inspect.output;
  EXPECT_NE(inspect.output.find("layers: 25 -> 16 -> 8 -> 2"), std::string::npos) << inspect.output;
  EXPECT_NE(inspect.output.find(error), std::string::npos) << inspect.output;
  const auto eval = run_cdds("eval --controllers cdds --policy " + actor_ +
                             " --world worlds/eval/corridor.yaml --runs 1 --out " +
                             (dir_ / "eval").string());
  EXPECT_EQ(eval.exit_code, 2) << eval.output;
  EXPECT_NE(eval.output.find(error), std::string::npos) << eval.output;
  const auto exported = run_cdds("export --actor " + actor_ + " --out " + (dir_ / "x.h5").string());
  EXPECT_EQ(exported.exit_code, 2) << exported.output;
  EXPECT_NE(exported.output.find(error), std::string::npos) << exported.output;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
}

TEST_F(InspectCliTest, AFileOfBeforeChecksumsIsReexportedOnce) {
  cdds::test::strip_checksums(actor_);
  const auto inspect = run_cdds("inspect " + actor_);
  EXPECT_EQ(inspect.exit_code, 0) << inspect.output;
  EXPECT_NE(inspect.output.find("content_sha256: (none)"), std::string::npos) << inspect.output;
  EXPECT_NE(inspect.output.find("verifies: no checksum"), std::string::npos) << inspect.output;
  const std::string fresh = (dir_ / "fresh.h5").string();
  const auto exported = run_cdds("export --actor " + actor_ + " --out " + fresh);
  EXPECT_EQ(exported.exit_code, 0) << exported.output;
  const std::string warning = "cdds: warning: " + actor_ + ": no content checksum";
  EXPECT_NE(exported.output.find(warning), std::string::npos) << exported.output;
  EXPECT_EQ(exported.output.find(warning), exported.output.rfind(warning)) << "warned twice";
  const auto again = run_cdds("inspect " + fresh);
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("verifies: yes"), std::string::npos) << again.output;
  const cdds::deploy::ActorModel back = cdds::deploy::load_actor(fresh);
  for (size_t i = 0; i < back.W.size(); ++i) EXPECT_EQ(back.W[i], model_.W[i]) << i;
  EXPECT_EQ(back.meta.guard.margin, model_.meta.guard.margin);
}

TEST_F(InspectCliTest, ACheckpointIsDescribedAndVerifies) {
  cdds::rl::Td3 td3(cdds::rl::Td3Config{}, cdds::rl::network_preset("small", 25, 2), 25, 2, 1);
  const std::string ckpt = (dir_ / "checkpoint.h5").string();
  cdds::train::save_checkpoint(ckpt, {"seed: 4\ntd3: {tau: 0.005}\n", "hash42", 7},
                               [&](const auto& fn) {
                                 fn("", [&](cdds::StateVisitor& v) { td3.visit(v); });
                               });
  const auto r = run_cdds("inspect " + ckpt);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const std::string& want : std::vector<std::string>{
           ckpt + ": training checkpoint (cdds-checkpoint, format version 1)", "episodes: 7",
        "actor layers: 25 -> ", "config_hash: \"hash42\"", "  td3: {tau: 0.005}",
        "verifies: yes"}) {
    EXPECT_NE(r.output.find(want), std::string::npos) << want << "\n" << r.output;
  }
  cdds::test::xor_dataset_byte(ckpt, "progress/episodes", 0, 0x01);
  const auto bad = run_cdds("inspect " + ckpt);
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find(ckpt + ": progress/episodes: content does not match"),
            std::string::npos)
      << bad.output;
}

// The whole-file digest (docs/formats.md, "File digest"): shown by inspect; a raw changed byte
// is refused by inspect and eval with one line, before HDF5 read the file (nothing of it
// printed); a file without one is inspected with "absent" and refused with --require-digest,
// given before or after the subcommand.
TEST_F(InspectCliTest, TheFileDigestIsShownCheckedFirstAndRequiredOnRequest) {
  const auto ok = run_cdds("inspect " + actor_);
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  const std::string digest = cdds::deploy::load_actor(actor_).file_sha256;
  EXPECT_NE(ok.output.find("file digest: verified (sha256 " + digest + " of the "),
            std::string::npos)
      << ok.output;
  cdds::test::xor_byte(actor_, cdds::test::dataset_offset(actor_, "actor/layer1/W") + 5, 0x01);
  const std::string error = "cdds: error: " + actor_ +
                            ": file digest: the file's SHA-256 does not match its digest";
  for (const std::string& cmd :
       {"inspect " + actor_, "eval --controllers cdds --policy " + actor_ +
                                 " --world worlds/eval/corridor.yaml --runs 1 --out " +
                                 (dir_ / "eval").string()}) {
    const auto r = run_cdds(cmd);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(error), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("layers:"), std::string::npos) << r.output;
  }
  cdds::deploy::save_actor(actor_, model_);
  cdds::test::strip_file_digest(actor_);
  const auto absent = run_cdds("inspect " + actor_);
  EXPECT_EQ(absent.exit_code, 0) << absent.output;
  EXPECT_NE(absent.output.find("file digest: absent"), std::string::npos) << absent.output;
  EXPECT_NE(absent.output.find("verifies: yes"), std::string::npos) << absent.output;
  for (const std::string& cmd : {"--require-digest inspect " + actor_,
                                 "inspect --require-digest " + actor_,
                                 "export --actor " + actor_ + " --out " +
                                     (dir_ / "y.h5").string() + " --require-digest"}) {
    const auto r = run_cdds(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find("cdds: error: " + actor_ + ": no file digest"), std::string::npos)
        << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "y.h5"));
  // Re-exported, it has one again.
  const auto exported = run_cdds("export --actor " + actor_ + " --out " + (dir_ / "z.h5").string());
  EXPECT_EQ(exported.exit_code, 0) << exported.output;
  EXPECT_EQ(run_cdds("--require-digest inspect " + (dir_ / "z.h5").string()).exit_code, 0);
  // The fuzzer's HDF5 heap overflow, refused before HDF5 parses it.
  const auto finding = run_cdds("inspect --require-digest " + std::string(CDDS_SOURCE_DIR) +
                                "/tests/deploy/data/hdf5_attribute_heap_overflow.h5");
  EXPECT_EQ(finding.exit_code, 2) << finding.output;
  EXPECT_NE(finding.output.find("no file digest"), std::string::npos) << finding.output;
}

TEST_F(InspectCliTest, OtherFilesAreClearErrors) {
  const auto missing = run_cdds("inspect " + (dir_ / "none.h5").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("no such file"), std::string::npos) << missing.output;
}

}  // namespace
