#include "cdds/deploy/actor_model.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <string>

#include "cdds/deploy/observation.hpp"
#include "cdds/io/h5_file.hpp"
#include "random_actor.hpp"

namespace fs = std::filesystem;
using cdds::InputError;
using cdds::io::H5File;
using namespace cdds::deploy;
using cdds::deploy::testing::random_actor;

namespace {

class ActorModelTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cdds_actor_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    meta_.config_hash = "c0ffee1234";
    meta_.git_revision = "abcdef012345";
    meta_.v_max = 0.8;
    meta_.omega_max = 1.2;
    meta_.output_filter_alpha = 0.25;
    model_ = random_actor({25, 16, 8, 2}, {"relu", "relu", "tanh"}, 5, meta_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }

  // Writes `m` in the layout docs/formats.md describes, independently of save_actor, leaving
  // out the datasets named in `skip`, then lets `tamper` damage the file.
  std::string write_raw(const std::string& name, const ActorModel& m,
                        const std::function<void(H5File&)>& tamper = {},
                        const std::set<std::string>& skip = {}) {
    const std::string path = file(name);
    H5File f = H5File::create(path);
    auto want = [&](const std::string& item) { return skip.count(item) == 0; };
    for (size_t i = 0; i < m.W.size(); ++i) {
      const std::string layer = "actor/layer" + std::to_string(i);
      Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> w = m.W[i];
      if (want(layer + "/W")) {
        f.write(layer + "/W", w.data(), {size_t(w.rows()), size_t(w.cols())});
      }
      if (want(layer + "/b")) f.write(layer + "/b", m.b[i].data(), {size_t(m.b[i].size())});
    }
    std::string acts;
    for (size_t i = 0; i < m.activations.size(); ++i) acts += (i ? "," : "") + m.activations[i];
    if (want("actor/activations")) f.write_string("actor/activations", acts);
    const PolicyMeta& p = m.meta;
    const int64_t beams = p.lidar_beams;
    const int64_t bins = p.lidar_bins;
    if (want("meta/obs_layout")) f.write_string("meta/obs_layout", observation_layout(p.lidar_bins));
    if (want("meta/action_mapping")) f.write_string("meta/action_mapping", kActionMapping);
    if (want("meta/lidar_beams")) f.write("meta/lidar_beams", &beams, {});
    if (want("meta/lidar_bins")) f.write("meta/lidar_bins", &bins, {});
    if (want("meta/lidar_fov")) f.write("meta/lidar_fov", &p.lidar_fov, {});
    if (want("meta/lidar_range_min")) f.write("meta/lidar_range_min", &p.lidar_range_min, {});
    if (want("meta/lidar_range_max")) f.write("meta/lidar_range_max", &p.lidar_range_max, {});
    if (want("meta/v_max")) f.write("meta/v_max", &p.v_max, {});
    if (want("meta/omega_max")) f.write("meta/omega_max", &p.omega_max, {});
    if (want("meta/config_hash")) f.write_string("meta/config_hash", p.config_hash);
    if (want("meta/git_revision")) f.write_string("meta/git_revision", p.git_revision);
    if (want("format")) f.set_attribute("", "format", "cdds-actor");
    if (want("format_version")) f.set_attribute("", "format_version", int64_t{1});
    if (tamper) tamper(f);
    f.close();
    return path;
  }

  // The message of the InputError load_actor throws for `path`; fails the test if none.
  static std::string load_error(const std::string& path) {
    try {
      load_actor(path);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " loaded without error";
    return "";
  }
  // The message of the InputError `f` throws.
  template <typename F>
  static std::string error_of(F f) {
    try {
      f();
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error";
    return "";
  }

  fs::path dir_;
  PolicyMeta meta_;
  ActorModel model_;
};

void expect_same(const ActorModel& a, const ActorModel& b) {
  ASSERT_EQ(a.W.size(), b.W.size());
  for (size_t i = 0; i < a.W.size(); ++i) {
    EXPECT_EQ(a.W[i], b.W[i]) << "layer " << i;
    EXPECT_EQ(a.b[i], b.b[i]) << "layer " << i;
  }
  EXPECT_EQ(a.activations, b.activations);
  EXPECT_EQ(a.meta.lidar_beams, b.meta.lidar_beams);
  EXPECT_EQ(a.meta.lidar_bins, b.meta.lidar_bins);
  EXPECT_EQ(a.meta.lidar_fov, b.meta.lidar_fov);
  EXPECT_EQ(a.meta.lidar_range_min, b.meta.lidar_range_min);
  EXPECT_EQ(a.meta.lidar_range_max, b.meta.lidar_range_max);
  EXPECT_EQ(a.meta.v_max, b.meta.v_max);
  EXPECT_EQ(a.meta.omega_max, b.meta.omega_max);
  EXPECT_EQ(a.meta.config_hash, b.meta.config_hash);
  EXPECT_EQ(a.meta.git_revision, b.meta.git_revision);
}

TEST_F(ActorModelTest, SaveLoadRoundTripIsExact) {
  const std::string path = file("actor.h5");
  save_actor(path, model_);
  const ActorModel back = load_actor(path);
  expect_same(model_, back);
  EXPECT_EQ(back.meta.obs_layout, "lidar_bins[21],v_user,omega_user,v_chair,omega_chair");
  EXPECT_EQ(back.meta.output_filter_alpha, 0.25);
  EXPECT_EQ(back.meta.control_period, 0.1);
  EXPECT_EQ(layer_sizes(back), (std::vector<int>{25, 16, 8, 2}));
  EXPECT_EQ(back.meta.action_mode, ActionMode::kAbsolute);
}

TEST_F(ActorModelTest, ObservationHistoryRoundTripsAndIsValidated) {
  PolicyMeta meta = meta_;
  meta.obs_history = {3, 10};
  const ActorModel m = random_actor({21 * 3 + 4, 8, 2}, {"relu", "tanh"}, 5, meta);
  const std::string path = file("history.h5");
  save_actor(path, m);
  EXPECT_EQ(H5File::open_read(path).read_int64s("meta/obs_history"), (std::vector<int64_t>{3, 10}));
  const ActorModel back = load_actor(path);
  EXPECT_EQ(back.meta.obs_history, (std::vector<int>{3, 10}));
  EXPECT_EQ(back.meta.obs_layout, "lidar_bins[21],v_user,omega_user,v_chair,omega_chair,"
                                  "lidar_bins_lag3[21],lidar_bins_lag10[21]");
  // Without history the dataset is absent (files of earlier versions load unchanged).
  save_actor(file("plain.h5"), model_);
  EXPECT_FALSE(H5File::open_read(file("plain.h5")).has("meta/obs_history"));
  // The input layer must take the lagged bins; lags must be increasing and in range.
  ActorModel bad = m;
  bad.meta.obs_history = {3};
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("46 inputs"),
            std::string::npos);
  bad = m;
  bad.meta.obs_history = {10, 3};
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); })
                .find("meta/obs_history: lags must be strictly increasing"),
            std::string::npos);
  const std::string msg = load_error(write_raw("lag0.h5", model_, [](H5File& f) {
    const int64_t lags[1] = {0};
    f.write("meta/obs_history", lags, {1});
  }));
  EXPECT_NE(msg.find("meta/obs_history: lags must be in [1, 1000]"), std::string::npos) << msg;
}

TEST_F(ActorModelTest, GuardAndChairRoundTripAndAreValidated) {
  ActorModel m = model_;
  m.meta.guard = {0.2, 0.04, 1.5, 0.4, 0.25, 0.2, true, 0.5};
  m.meta.chair.length = 1.2;
  m.meta.chair.half_track = 0.3;
  m.meta.chair.wheel_accel_max = 5;
  m.meta.chair.motor_steps = 8;
  const std::string path = file("guard.h5");
  save_actor(path, m);
  EXPECT_EQ(H5File::open_read(path).read_double("meta/guard_horizon"), 0.2);
  const ActorModel back = load_actor(path);
  EXPECT_EQ(back.meta.guard.horizon, 0.2);
  EXPECT_EQ(back.meta.guard.margin, 0.04);
  EXPECT_EQ(back.meta.guard.memory, 1.5);
  EXPECT_EQ(back.meta.guard.backup_after, 0.4);
  EXPECT_EQ(back.meta.guard.backup_distance, 0.25);
  EXPECT_EQ(back.meta.guard.backup_speed, 0.2);
  EXPECT_TRUE(back.meta.guard.seen_only);
  EXPECT_EQ(back.meta.guard.start_free, 0.5);
  EXPECT_EQ(back.meta.chair.length, 1.2);
  EXPECT_EQ(back.meta.chair.half_track, 0.3);
  EXPECT_EQ(back.meta.chair.wheel_accel_max, 5);
  EXPECT_EQ(back.meta.chair.motor_steps, 8);
  // Files of earlier versions have no guard.
  const ActorModel old = load_actor(write_raw("noguard.h5", model_));
  EXPECT_EQ(old.meta.guard.horizon, 0.0);
  EXPECT_EQ(old.meta.chair.width, 0.7);
  EXPECT_EQ(old.meta.chair.motor_steps, 4);
  EXPECT_EQ(old.meta.guard.backup_after, 0.0);  // and no back-up
  EXPECT_FALSE(old.meta.guard.seen_only);
  ActorModel bad = m;
  bad.meta.guard.horizon = -1;
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/guard_horizon"),
            std::string::npos);
  bad = m;
  bad.meta.guard.memory = 30;
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/guard_memory"),
            std::string::npos);
  bad = m;
  bad.meta.guard.backup_after = -0.1;
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/guard_backup_after"),
            std::string::npos);
  bad = m;
  bad.meta.guard.backup_distance = 3;
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/guard_backup_distance"),
            std::string::npos);
  bad = m;
  bad.meta.guard.backup_speed = 2 * m.meta.v_max;  // faster than the chair goes
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/guard_backup_speed"),
            std::string::npos);
  bad = m;
  bad.meta.guard.start_free = 2.5;
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/guard_start_free"),
            std::string::npos);
  bad = m;
  bad.meta.chair.motor_steps = 0;
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/motor_steps"),
            std::string::npos);
  bad = m;
  bad.meta.chair.wheel_radius = 0;
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/wheel_radius"),
            std::string::npos);
  const std::string msg = load_error(write_raw("badguard.h5", model_, [](H5File& f) {
    const double margin = 2;
    f.write("meta/guard_margin", &margin, {});
  }));
  EXPECT_NE(msg.find("meta/guard_margin: must be in [0, 1] m"), std::string::npos) << msg;
}

TEST_F(ActorModelTest, OdometryToleranceRoundTripsAndIsWrittenOnlyWhenSet) {
  ActorModel m = model_;
  m.meta.guard.horizon = 0.1;
  const std::string off = file("tol0.h5");
  save_actor(off, m);
  EXPECT_FALSE(H5File::open_read(off).has("meta/guard_odometry_tolerance"));
  EXPECT_EQ(load_actor(off).meta.guard.odometry_tolerance, 0.0);
  m.meta.guard.odometry_tolerance = 0.05;
  const std::string on = file("tol5.h5");
  save_actor(on, m);
  EXPECT_EQ(load_actor(on).meta.guard.odometry_tolerance, 0.05);
  ActorModel bad = m;
  bad.meta.guard.odometry_tolerance = 0.6;
  EXPECT_NE(error_of([&] { validate_actor(bad, "m"); }).find("meta/guard_odometry_tolerance"),
            std::string::npos);
  const std::string msg = load_error(write_raw("badtol.h5", model_, [](H5File& f) {
    const double tolerance = -0.1;
    f.write("meta/guard_odometry_tolerance", &tolerance, {});
  }));
  EXPECT_NE(msg.find("meta/guard_odometry_tolerance: must be in [0, 0.5]"), std::string::npos)
      << msg;
}

TEST_F(ActorModelTest, ResidualActionModeRoundTrips) {
  const std::string path = file("residual.h5");
  ActorModel m = model_;
  m.meta.action_mode = ActionMode::kResidual;
  save_actor(path, m);
  EXPECT_EQ(H5File::open_read(path).read_string("meta/action_mapping"), kResidualActionMapping);
  EXPECT_EQ(load_actor(path).meta.action_mode, ActionMode::kResidual);
}

TEST_F(ActorModelTest, FileLayoutIsTheDocumentedOne) {
  const std::string path = file("actor.h5");
  save_actor(path, model_);
  H5File f = H5File::open_read(path);
  EXPECT_EQ(f.attribute("", "format"), "cdds-actor");
  EXPECT_EQ(f.attribute_int("", "format_version"), 1);
  EXPECT_EQ(f.shape("actor/layer0/W"), (std::vector<size_t>{16, 25}));
  EXPECT_EQ(f.shape("actor/layer2/b"), (std::vector<size_t>{2}));
  // Row-major out x in: element (r, c) at r * in + c.
  const std::vector<float> w = f.read_floats("actor/layer1/W");
  EXPECT_EQ(w[3 * 16 + 5], model_.W[1](3, 5));
  EXPECT_EQ(f.read_string("actor/activations"), "relu,relu,tanh");
  EXPECT_EQ(f.read_int64("meta/lidar_beams"), 360);
  EXPECT_EQ(f.read_int64("meta/lidar_bins"), 21);
  EXPECT_EQ(f.read_double("meta/v_max"), 0.8);
  // The independent writer of this test produces a file load_actor accepts.
  expect_same(model_, load_actor(write_raw("raw.h5", model_)));
}

TEST_F(ActorModelTest, OptionalMetadataDefaults) {
  const ActorModel back = load_actor(write_raw("optional.h5", model_));
  EXPECT_EQ(back.meta.output_filter_alpha, 0.0);
  EXPECT_EQ(back.meta.control_period, 0.1);
}

TEST_F(ActorModelTest, SaveIsAtomicAndKeepsNoTemporary) {
  const std::string path = file("actor.h5");
  save_actor(path, model_);
  ActorModel bad = model_;
  bad.W[1](0, 0) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(save_actor(path, bad), InputError);
  expect_same(model_, load_actor(path));
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST_F(ActorModelTest, MissingLayerIsNamed) {
  // layer1 left out entirely: layer0 and layer2 remain.
  const std::string path = write_raw("gap.h5", model_, {}, {"actor/layer1/W", "actor/layer1/b"});
  const std::string msg = load_error(path);
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("actor/layer1: missing layer"), std::string::npos) << msg;
  EXPECT_NE(load_error(write_raw("nob.h5", model_, {}, {"actor/layer2/b"})).find("actor/layer2/b"),
            std::string::npos);
}

TEST_F(ActorModelTest, ShapeMismatchIsNamed) {
  const std::string path = write_raw("shape.h5", model_, [](H5File& f) {
    std::vector<float> w(16 * 7, 0.1f);
    f.write("actor/layer1/W", w.data(), {7, 16});  // layer2 expects 8 inputs
    f.write("actor/layer1/b", w.data(), {7});
  });
  std::string msg = load_error(path);
  EXPECT_NE(msg.find("actor/layer2/W"), std::string::npos) << msg;
  EXPECT_NE(msg.find("found [2, 8]"), std::string::npos) << msg;

  msg = load_error(write_raw("input.h5", random_actor({24, 8, 2}, {"relu", "tanh"}, 1, meta_)));
  EXPECT_NE(msg.find("actor/layer0/W"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lidar_bins + 4"), std::string::npos) << msg;

  msg = load_error(write_raw("out.h5", random_actor({25, 8, 3}, {"relu", "tanh"}, 1, meta_)));
  EXPECT_NE(msg.find("2 outputs"), std::string::npos) << msg;

  msg = load_error(write_raw("bias.h5", model_, [](H5File& f) {
    const float b[3] = {0, 0, 0};
    f.write("actor/layer2/b", b, {3});
  }));
  EXPECT_NE(msg.find("actor/layer2/b"), std::string::npos) << msg;

  msg = load_error(write_raw("rank.h5", model_, [](H5File& f) {
    std::vector<float> w(16 * 25, 0.f);
    f.write("actor/layer0/W", w.data(), {16 * 25});
  }));
  EXPECT_NE(msg.find("expected a 2-D array"), std::string::npos) << msg;
}

TEST_F(ActorModelTest, WrongFormatAttributeIsNamed) {
  std::string msg = load_error(write_raw("fmt.h5", model_, [](H5File& f) {
    f.set_attribute("", "format", "cdds-checkpoint");
  }));
  EXPECT_NE(msg.find("/@format: expected \"cdds-actor\", got \"cdds-checkpoint\""),
            std::string::npos)
      << msg;
  msg = load_error(write_raw("nofmt.h5", model_, {}, {"format"}));
  EXPECT_NE(msg.find("not a cdds actor file"), std::string::npos) << msg;
  msg = load_error(write_raw("ver.h5", model_, [](H5File& f) {
    f.set_attribute("", "format_version", int64_t{2});
  }));
  EXPECT_NE(msg.find("unsupported version 2"), std::string::npos) << msg;
}

TEST_F(ActorModelTest, BadActivationsAndMetadataAreNamed) {
  std::string msg = load_error(write_raw("act.h5", model_, [](H5File& f) {
    f.write_string("actor/activations", "relu,gelu,tanh");
  }));
  EXPECT_NE(msg.find("unknown activation \"gelu\""), std::string::npos) << msg;
  msg = load_error(write_raw("nacts.h5", model_, [](H5File& f) {
    f.write_string("actor/activations", "relu,tanh");
  }));
  EXPECT_NE(msg.find("actor/activations: expected 3 entries"), std::string::npos) << msg;
  msg = load_error(write_raw("vmax.h5", model_, [](H5File& f) {
    const double zero = 0;
    f.write("meta/v_max", &zero, {});
  }));
  EXPECT_NE(msg.find("meta/v_max: must be finite and > 0"), std::string::npos) << msg;
  msg = load_error(write_raw("layout.h5", model_, [](H5File& f) {
    f.write_string("meta/obs_layout", "lidar_bins[21],v_user,omega_user");
  }));
  EXPECT_NE(msg.find("meta/obs_layout"), std::string::npos) << msg;
  msg = load_error(write_raw("mapping.h5", model_, [](H5File& f) {
    f.write_string("meta/action_mapping", "v_ref=v_max*a1");
  }));
  EXPECT_NE(msg.find("meta/action_mapping"), std::string::npos) << msg;
  msg = load_error(write_raw("beams.h5", model_, [](H5File& f) {
    const double beams = 360;
    f.write("meta/lidar_beams", &beams, {});  // a float where an integer belongs
  }));
  EXPECT_NE(msg.find("meta/lidar_beams: expected int64, found float64"), std::string::npos) << msg;
  msg = load_error(write_raw("nohash.h5", model_, {}, {"meta/config_hash"}));
  EXPECT_NE(msg.find("meta/config_hash: no such dataset"), std::string::npos) << msg;
  msg = load_error(write_raw("nan.h5", model_, [](H5File& f) {
    std::vector<float> b(8, 0.f);
    b[3] = std::numeric_limits<float>::infinity();
    f.write("actor/layer1/b", b.data(), {8});
  }));
  EXPECT_NE(msg.find("actor/layer1/b: holds non-finite values"), std::string::npos) << msg;
}

TEST_F(ActorModelTest, CorruptOrForeignFilesAreInputErrors) {
  const std::string path = file("actor.h5");
  save_actor(path, model_);
  fs::resize_file(path, fs::file_size(path) / 2);
  EXPECT_NE(load_error(path).find("actor.h5"), std::string::npos);
  const std::string text = file("actor.yaml");
  std::ofstream(text) << "actor: [1, 2, 3]\n";
  EXPECT_NE(load_error(text).find("not a readable HDF5 file"), std::string::npos);
  EXPECT_NE(load_error(file("missing.h5")).find("no such file"), std::string::npos);
}

TEST_F(ActorModelTest, InMemoryValidation) {
  EXPECT_NO_THROW(validate_actor(model_, "m"));
  ActorModel m = model_;
  m.meta.lidar_bins = 20;
  EXPECT_THROW(validate_actor(m, "m"), InputError);
  m = model_;
  m.meta.output_filter_alpha = 1.0;
  EXPECT_THROW(validate_actor(m, "m"), InputError);
  m = model_;
  m.meta.lidar_range_max = m.meta.lidar_range_min;
  EXPECT_THROW(validate_actor(m, "m"), InputError);
  m = model_;
  m.meta.arbitration_free_range = 1.5;
  m.meta.arbitration_full_range = 1.5;  // must be below free_range
  EXPECT_THROW(validate_actor(m, "m"), InputError);
  m.meta.arbitration_full_range = 0.8;
  EXPECT_NO_THROW(validate_actor(m, "m"));
  m.meta.arbitration_free_range = -1;
  EXPECT_THROW(validate_actor(m, "m"), InputError);
  m = model_;
  m.meta.output_filter_fade_range = -0.5;
  EXPECT_THROW(validate_actor(m, "m"), InputError);
  m = model_;
  m.b.pop_back();
  EXPECT_THROW(validate_actor(m, "m"), InputError);
  EXPECT_THROW(make_zero_actor({25, 2}, {"relu", "tanh"}, meta_), InputError);
}

}  // namespace
