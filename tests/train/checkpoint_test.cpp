#include "cdds/train/checkpoint.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "cdds/core/error.hpp"
#include "cdds/io/h5_checksum.hpp"
#include "cdds/rl/replay_buffer.hpp"
#include "cdds/rl/td3.hpp"
#include "support/h5_tamper.hpp"
#include "support/run_command.hpp"

using namespace cdds;
namespace fs = std::filesystem;

namespace {
rl::NetworksConfig tiny_nets() {
  rl::NetworksConfig n = rl::network_preset("small", 5, 2);
  return n;
}
}  // namespace

TEST(Checkpoint, RoundTripRestoresTd3AndBufferExactly) {
  const fs::path dir = test::fresh_dir("ckpt_roundtrip");
  fs::create_directories(dir);
  rl::Td3Config cfg;
  cfg.batch_size = 8;
  rl::Td3 a(cfg, tiny_nets(), 5, 2, 11);
  rl::ReplayBuffer buf_a(5, 2, 100, 3);
  Rng rng(5);
  for (int i = 0; i < 30; ++i) {
    Eigen::VectorXf o = Eigen::VectorXf::NullaryExpr(5, [&] { return float(rng.normal()); });
    Eigen::VectorXf u = Eigen::VectorXf::NullaryExpr(2, [&] { return float(rng.uniform(-1, 1)); });
    buf_a.add(o, u, float(rng.normal()), o * 0.5f, i % 7 == 0, false);
  }
  rl::Batch batch;
  for (int i = 0; i < 3; ++i) {
    buf_a.sample(8, batch);
    a.update(batch);
  }
  const std::string path = (dir / "c.h5").string();
  auto visit_a = [&](const auto& fn) {
    fn("", [&](StateVisitor& v) { a.visit(v); });
    fn("", [&](StateVisitor& v) { buf_a.visit(v); });
  };
  train::save_checkpoint(path, {"seed: 1\n", "abc", 7}, visit_a);

  rl::Td3 b(cfg, tiny_nets(), 5, 2, 999);  // other initial weights
  rl::ReplayBuffer buf_b(5, 2, 100, 42);
  train::load_checkpoint(path, [&](const auto& fn) {
    fn("", [&](StateVisitor& v) { b.visit(v); });
    fn("", [&](StateVisitor& v) { buf_b.visit(v); });
  });
  EXPECT_EQ(a.actor().params(), b.actor().params());
  EXPECT_EQ(a.critic2_target().params(), b.critic2_target().params());
  EXPECT_EQ(a.iterations(), b.iterations());
  ASSERT_EQ(buf_a.size(), buf_b.size());
  // Same next samples and same next update: every RNG and Adam moment came back.
  rl::Batch ba, bb;
  buf_a.sample(8, ba);
  buf_b.sample(8, bb);
  EXPECT_EQ(ba.obs, bb.obs);
  a.update(ba);
  b.update(bb);
  EXPECT_EQ(a.actor().params(), b.actor().params());
  EXPECT_EQ(a.critic1().params(), b.critic1().params());

  const train::CheckpointHeader h = train::read_checkpoint_header(path);
  EXPECT_EQ(h.config_yaml, "seed: 1\n");
  EXPECT_EQ(h.config_hash, "abc");
  EXPECT_EQ(h.episodes, 7);
  fs::remove_all(dir);
}

TEST(Checkpoint, ForeignTruncatedAndMismatchedFilesAreClearErrors) {
  const fs::path dir = test::fresh_dir("ckpt_bad");
  fs::create_directories(dir);
  rl::Td3Config cfg;
  rl::Td3 a(cfg, tiny_nets(), 5, 2, 1);
  auto visit = [&](const auto& fn) { fn("", [&](StateVisitor& v) { a.visit(v); }); };
  const std::string good = (dir / "good.h5").string();
  train::save_checkpoint(good, {"x", "h", 1}, visit);

  // Truncated: the first half of a valid file.
  const std::string cut = (dir / "cut.h5").string();
  {
    const std::string bytes = test::slurp(good);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  EXPECT_THROW(train::load_checkpoint(cut, visit), InputError);
  // Not HDF5 at all.
  const std::string text = (dir / "text.h5").string();
  std::ofstream(text) << "not a checkpoint\n";
  EXPECT_THROW(train::read_checkpoint_header(text), InputError);
  // HDF5, but not a cdds checkpoint.
  const std::string foreign = (dir / "foreign.h5").string();
  {
    io::H5File f = io::H5File::create(foreign);
    const float x = 1;
    f.write("data", &x, {1});
  }
  try {
    train::read_checkpoint_header(foreign);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a cdds checkpoint"), std::string::npos) << e.what();
  }
  // A checkpoint of other network sizes.
  rl::Td3 big(cfg, rl::network_preset("small", 6, 2), 6, 2, 1);
  EXPECT_THROW(train::load_checkpoint(good, [&](const auto& fn) {
                 fn("", [&](StateVisitor& v) { big.visit(v); });
               }),
               InputError);
  fs::remove_all(dir);
}

// The message of the InputError `f` throws ("" and a failure if none).
template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(Checkpoint, AChangedByteIsRefusedNamingTheDataset) {
  const fs::path dir = test::fresh_dir("ckpt_checksum");
  fs::create_directories(dir);
  rl::Td3Config cfg;
  rl::Td3 a(cfg, tiny_nets(), 5, 2, 1);
  auto visit = [&](const auto& fn) { fn("", [&](StateVisitor& v) { a.visit(v); }); };
  const std::string path = (dir / "c.h5").string();
  train::save_checkpoint(path, {"seed: 1\n", "h", 3}, visit);
  EXPECT_EQ(io::H5File::open_read(path).attribute("", "content_sha256").size(), 64u);
  EXPECT_NO_THROW(train::load_checkpoint(path, visit));

  // One bit of one actor weight.
  std::string weight;
  {
    const io::H5File f = io::H5File::open_read(path);  // closed before the file is changed
    for (const std::string& name : io::list_datasets(f)) {
      if (name.find("actor") != std::string::npos && f.type_name(name) == "float32") {
        weight = name;
        break;
      }
    }
  }
  ASSERT_FALSE(weight.empty());
  test::xor_dataset_byte(path, weight, 5, 0x01);
  std::string msg = error_of([&] { train::load_checkpoint(path, visit); });
  EXPECT_EQ(msg, path + ": " + weight +
                     ": content does not match its SHA-256 (changed after the file was written: "
                     "corrupt or edited)");
  EXPECT_NE(error_of([&] { train::read_checkpoint_header(path); }).find(weight),
            std::string::npos);
  // The config the run resumes with.
  train::save_checkpoint(path, {"seed: 1\n", "h", 3}, visit);
  test::xor_dataset_byte(path, "config/yaml", 6, 0x02);  // "seed: 1" -> "seed: 3"
  msg = error_of([&] { train::read_checkpoint_header(path); });
  EXPECT_NE(msg.find(path + ": config/yaml: content does not match"), std::string::npos) << msg;
  // Written before checksums: loads, with one warning.
  train::save_checkpoint(path, {"seed: 1\n", "h", 3}, visit);
  test::strip_checksums(path);
  ::testing::internal::CaptureStderr();
  EXPECT_NO_THROW(train::load_checkpoint(path, visit));
  EXPECT_EQ(train::read_checkpoint_header(path).episodes, 3);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err, "cdds: warning: " + path +
                     ": no file digest (written before cdds wrote them), read by HDF5 "
                     "unverified; the next checkpoint of the run will have one\n"
                     "cdds: warning: " + path +
                     ": no content checksum (written before cdds checked them), loaded "
                     "unverified; the next checkpoint of the run will have one\n");
  fs::remove_all(dir);
}
