#include "cdds/deploy/command_choice.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace cdds::deploy;

namespace {

TEST(CommandCandidates, TheGridNearestFirstWithoutTheCommandItself) {
  CommandCandidates c;
  // Scale 1 with its 11 turns (0.3 is none of them), then 4 scales x 12 turns.
  const size_t n = command_candidates(0.5, 0.3, 1.0, 1.0, &c);
  EXPECT_EQ(n, 11u + 4 * 12);
  for (size_t i = 0; i < n; ++i) {
    EXPECT_FALSE(c[i].v == 0.5 && c[i].omega == 0.3) << i;
    const double dv = c[i].v - 0.5, dw = c[i].omega - 0.3;
    EXPECT_DOUBLE_EQ(c[i].cost, dv * dv + dw * dw);
    if (i == 0) continue;
    EXPECT_LE(c[i - 1].cost, c[i].cost) << i;
    if (c[i - 1].cost == c[i].cost) {
      EXPECT_LT(c[i - 1].order, c[i].order) << i;
    }
  }
  // The nearest: the same speed, a nearest turn of the grid (0.2 or 0.4, 0.1 rad/s off); the
  // farthest: a stop turning fully right.
  EXPECT_EQ(c[0].v, 0.5);
  EXPECT_NEAR(std::abs(c[0].omega - 0.3), 0.1, 1e-9);
  EXPECT_EQ(c[n - 1].v, 0.0);
  EXPECT_EQ(c[n - 1].omega, -1.0);
  // A stop has no other speeds to try, only turns on the spot (0 itself is in the grid).
  EXPECT_EQ(command_candidates(0, 0, 1.0, 1.0, &c), 10u);
  for (size_t i = 0; i < 10; ++i) EXPECT_EQ(c[i].v, 0.0);
}

BackUp make_backup(double after = 0.3) {
  GuardSpec spec;
  spec.backup_after = after;
  spec.backup_distance = 0.3;
  spec.backup_speed = 0.25;
  return BackUp(spec, 1.1, 0.1, 1.0);
}

TEST(BackUp, StartsAfterStandingAgainstTheUsersForwardCommandForBackupAfterSeconds) {
  BackUp b = make_backup();
  for (int k = 0; k < 3; ++k) {
    EXPECT_FALSE(b.due()) << k;
    b.start(0.5);
    EXPECT_TRUE(b.forward());
    b.count(0.0, 0.0, false, 2.0);
  }
  // 0.3 s held: 0.3 m at 0.25 m/s, 12 periods.
  EXPECT_TRUE(b.due());
  EXPECT_EQ(b.left(), 12);
  b.start(0.5);
  b.stepped();
  b.count(-0.25, -0.25, true, 2.0);
  EXPECT_EQ(b.left(), 11);
  // Letting go of the joystick ends it.
  b.start(0.0);
  EXPECT_FALSE(b.forward());
  EXPECT_FALSE(b.due());
}

TEST(BackUp, GoesNoFartherThanTheChairHasComeBeyondItsLength) {
  BackUp b = make_backup();
  for (int k = 0; k < 3; ++k) {
    b.start(0.5);
    b.count(0.0, 0.0, false, 1.3);  // 0.2 m beyond its 1.1 m length
  }
  EXPECT_EQ(b.left(), 8);
  BackUp fresh = make_backup();
  for (int k = 0; k < 3; ++k) {
    fresh.start(0.5);
    fresh.count(0.0, 0.0, false, 0.5);  // not yet its length: nothing seen behind it
  }
  EXPECT_FALSE(fresh.due());
}

TEST(BackUp, CountsOnlyPeriodsAtRestWithTheUserPushingForward) {
  BackUp moving = make_backup();
  for (int k = 0; k < 10; ++k) {
    moving.start(0.5);
    moving.count(0.1, 0.0, false, 2.0);  // still moving
  }
  EXPECT_FALSE(moving.due());
  BackUp sent = make_backup();
  for (int k = 0; k < 10; ++k) {
    sent.start(0.5);
    sent.count(0.0, 0.3, false, 2.0);  // the guard lets it go forward
  }
  EXPECT_FALSE(sent.due());
  BackUp idle = make_backup();
  for (int k = 0; k < 10; ++k) {
    idle.start(0.01);  // below 5 % of v_max: not asking to go forward
    idle.count(0.0, 0.0, false, 2.0);
  }
  EXPECT_FALSE(idle.due());
  BackUp never = make_backup(0.0);  // backup_after 0: off
  for (int k = 0; k < 10; ++k) {
    never.start(0.5);
    never.count(0.0, 0.0, false, 2.0);
  }
  EXPECT_FALSE(never.due());
}

}  // namespace
