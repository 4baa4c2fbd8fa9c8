// People: the social force model's terms, people walking among walls, boxes, each other and the
// chair, the contacts and who caused them, the LiDAR seeing them, flows, determinism, and the
// world file's people sections.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "cdds/core/error.hpp"
#include "cdds/core/rng.hpp"
#include "cdds/sim/crowd.hpp"
#include "cdds/sim/simulation.hpp"
#include "cdds/sim/social_force.hpp"
#include "cdds/sim/world_spec.hpp"

using namespace cdds::sim;

namespace {

std::shared_ptr<const WorldSpec> world(const std::string& text) {
  return std::make_shared<const WorldSpec>(parse_world(text, "people.yaml"));
}

std::shared_ptr<const LidarSpec> quiet_lidar() {
  LidarSpec l;
  l.noise_sigma = 0;
  return std::make_shared<const LidarSpec>(l);
}

Simulation make_sim(const std::string& text) {
  return Simulation(world(text), std::make_shared<const ChairSpec>(), quiet_lidar());
}

std::string error_of(const std::string& text) {
  try {
    parse_world(text, "bad.yaml");
  } catch (const cdds::InputError& e) {
    return e.what();
  }
  return "no error";
}

// Distance from p to the rectangle (0 inside).
double rect_distance(const Rect& r, Vec2 p) {
  bool inside = false;
  const Vec2 q = nearest_point(r, p, &inside);
  return inside ? 0.0 : norm(p - q);
}

}  // namespace

TEST(SocialForce, TheDesiredForceRelaxesToThePreferredVelocity) {
  SocialForceSpec m;
  Vec2 v{0, 0};
  const double dt = 0.025;
  for (int k = 0; k < 400; ++k) v = v + dt * desired_force(m, {0, 0}, v, {100, 0}, 1.3);
  EXPECT_NEAR(v.x, 1.3, 1e-6);
  EXPECT_NEAR(v.y, 0.0, 1e-12);
  // After one relaxation time, 1 - 1/e of the way (semi-implicit Euler at a small step).
  v = {0, 0};
  for (int k = 0; k < 500; ++k) v = v + 0.001 * desired_force(m, {0, 0}, v, {100, 0}, 1.0);
  EXPECT_NEAR(v.x, 1 - std::exp(-1.0), 2e-3);
  // Standing: it brakes.
  EXPECT_LT(desired_force(m, {0, 0}, {1, 0}, {0, 0}, 0).x, 0);
}

TEST(SocialForce, OthersAheadSlowAndTurnAPersonAside) {
  SocialForceSpec m;
  // Walking +x at 1.3 m/s toward someone 1.5 m ahead walking the other way, a little to the left.
  const Vec2 f = interaction_force(m, {0, 0}, {1.3, 0}, {1.5, 0.1}, {-1.3, 0});
  EXPECT_LT(f.x, 0);  // slows down
  EXPECT_LT(f.y, 0);  // turns right, away from them
  // Someone behind and walking away exerts (nearly) nothing; nobody beyond the range at all.
  const Vec2 g = interaction_force(m, {0, 0}, {1.3, 0}, {-3, 0}, {-1.3, 0});
  EXPECT_LT(norm(g), 0.1 * norm(f));
  EXPECT_EQ(norm(interaction_force(m, {0, 0}, {1, 0}, {m.social_range + 0.1, 0}, {0, 0})), 0.0);
}

TEST(SocialForce, ObstaclesRepelAlongTheirNormalAndDecayWithDistance) {
  SocialForceSpec m;
  const Vec2 near = obstacle_force(m, {0, 0.4}, 0.25, {0, 0});
  const Vec2 far = obstacle_force(m, {0, 0.6}, 0.25, {0, 0});
  EXPECT_EQ(near.x, 0.0);
  EXPECT_GT(near.y, 0.0);
  const double ratio = std::exp(0.2 / m.sigma_obstacle);
  EXPECT_NEAR(near.y / far.y, ratio, 1e-9 * ratio);
  EXPECT_NEAR(near.y, m.factor_obstacle * std::exp(-0.15 / m.sigma_obstacle), 1e-12);
  // Touching, the full weight; the detour turns the part against the walk along the surface.
  EXPECT_NEAR(obstacle_force(m, {0, 0.25}, 0.25, {0, 0}).y, m.factor_obstacle, 1e-12);
  const Vec2 d = detour_force(m, {-2, 0}, {1, 0}, {-1, 0.1});  // a wall ahead, person above
  EXPECT_EQ(d.x, 0.0);
  EXPECT_NEAR(d.y, 2.0, 1e-12);
  EXPECT_NEAR(detour_force(m, {-2, 0}, {1, 0}, {-1, 0}).y, -2.0, 1e-12);  // head-on: right
  EXPECT_EQ(norm(detour_force(m, {0, 2}, {1, 0}, {0, 1})), 0.0);  // a wall beside: nothing
}

TEST(People, APersonWalksToTheirWaypointAroundABox) {
  Simulation sim = make_sim(R"(name: box
arena: {width: 12, height: 6}
boxes:
  - {center: [6, 3], size: [1.0, 1.0]}
people:
  - {route: [[2, 3.05], [10, 3]], speed: 1.2, radius: 0.25}
start: {pose: [1.0, 0.6, 0]}
)");
  sim.reset(1);
  const Rect box = sim.world().boxes[0];
  double closest = 1e9;
  for (int k = 0; k < 200; ++k) {
    sim.step(0, 0);
    const PersonState& p = sim.crowd().people()[0];
    closest = std::min(closest, rect_distance(box, p.position) - p.radius);
  }
  const PersonState& p = sim.crowd().people()[0];
  EXPECT_LT(norm(p.position - Vec2{10, 3}), 0.35);
  EXPECT_FALSE(p.walking);  // arrived (mode once): standing
  EXPECT_GT(closest, 0.0);  // never touched the box
  EXPECT_FALSE(sim.collided());
}

TEST(People, TwoPeopleWalkingTowardEachOtherInACorridorPassWithoutTouching) {
  Simulation sim = make_sim(R"(name: corridor
arena: {width: 14, height: 3.6, boundary_walls: false}
walls:
  - {from: [0, 0.6], to: [14, 0.6]}
  - {from: [0, 2.4], to: [14, 2.4]}
people:
  - {route: [[1, 1.5], [13, 1.5]], speed: 1.3, radius: 0.25}
  - {route: [[13, 1.52], [1, 1.52]], speed: 1.3, radius: 0.25}
start: {pose: [7, 3.1, 0]}
)");
  sim.reset(3);
  double closest = 1e9;
  for (int k = 0; k < 150; ++k) {
    sim.step(0, 0);
    const auto& ps = sim.crowd().people();
    closest = std::min(closest, norm(ps[0].position - ps[1].position) - ps[0].radius - ps[1].radius);
  }
  const auto& ps = sim.crowd().people();
  EXPECT_GT(closest, 0.01);
  EXPECT_GT(ps[0].position.x - ps[1].position.x, 0) << "they passed each other";
  EXPECT_GT(ps[0].position.x, 12);
  EXPECT_LT(ps[1].position.x, 2);
}

namespace {
// A still chair across a person's path in a hall, the person yielding or not.
std::string still_chair(const char* reacts) {
  return std::string(R"(name: still
arena: {width: 14, height: 8}
people:
  - {route: [[2, 4.0], [12, 4.0]], speed: 1.2, radius: 0.25, reacts: )") + reacts + R"(}
start: {pose: [7, 4.05, 1.5707963]}
)";
}
}  // namespace

TEST(People, APersonWhoYieldsStepsAroundAStillChair) {
  Simulation sim = make_sim(still_chair("yield"));
  sim.reset(1);
  double closest = 1e9;
  for (int k = 0; k < 200; ++k) {
    sim.step(0, 0);
    closest = std::min(closest, sim.nearest_person_distance());
    ASSERT_FALSE(sim.collided());
  }
  EXPECT_EQ(sim.crowd().person_caused_contacts(), 0);
  EXPECT_GT(closest, 0.05);
  EXPECT_GT(sim.crowd().people()[0].position.x, 11.6);  // got there all the same
  EXPECT_GT(sim.crowd().walking_lost(), 0.0);          // the detour cost them something
}

TEST(People, APersonWhoIgnoresTheChairWalksIntoItAndCausesTheContact) {
  Simulation sim = make_sim(still_chair("ignore"));
  sim.reset(1);
  double closest = 1e9;
  for (int k = 0; k < 100; ++k) {
    sim.step(0, 0);
    closest = std::min(closest, sim.nearest_person_distance());
    ASSERT_FALSE(sim.collided()) << "a person walking into a chair at rest is not the chair's";
  }
  EXPECT_EQ(sim.crowd().person_caused_contacts(), 1);
  EXPECT_EQ(closest, 0.0);
  // Their body never enters the footprint.
  Rect r{{sim.pose().x, sim.pose().y}, sim.chair().length / 2, sim.chair().width / 2,
         sim.pose().theta};
  const PersonState& p = sim.crowd().people()[0];
  EXPECT_GE(rect_distance(r, p.position), p.radius - 1e-6);
}

TEST(People, AChairDrivingIntoAStandingPersonCausesTheCollision) {
  Simulation sim = make_sim(R"(name: standing
arena: {width: 10, height: 6}
people:
  - {route: [[5, 3]], radius: 0.25, reacts: ignore}
start: {pose: [2, 3, 0]}
)");
  sim.reset(1);
  bool hit = false;
  for (int k = 0; k < 100 && !hit; ++k) {
    sim.step(0.6, 0);
    hit = sim.collided();
  }
  ASSERT_TRUE(hit);
  EXPECT_TRUE(sim.hit_person());
  EXPECT_EQ(sim.crowd().person_caused_contacts(), 0);
  EXPECT_NEAR(sim.pose().x + sim.chair().length / 2, 5 - 0.25, 0.05);
}

TEST(People, TheLidarSeesAPersonAtTheirDistanceAndTheReferenceAgrees) {
  Simulation sim = make_sim(R"(name: seen
arena: {width: 10, height: 6}
people:
  - {route: [[5, 3]], radius: 0.3}
start: {pose: [2, 3, 0]}
)");
  sim.reset(1);
  const auto& scan = sim.scan();
  const int mid = sim.lidar().beams / 2;  // beams mid-1 and mid straddle straight ahead
  const double sensor_x = 2 + sim.lidar().mount_x;
  const double expect = 5 - 0.3 - sensor_x;
  EXPECT_NEAR(std::min(scan[mid - 1], scan[mid]), expect, 1e-3);
  const std::vector<float> ref = sim.reference_scan();
  for (size_t i = 0; i < scan.size(); ++i) ASSERT_NEAR(scan[i], ref[i], 1e-4) << "beam " << i;
}

TEST(People, LegsSwingWithTheGait) {
  Simulation sim = make_sim(R"(name: legs
arena: {width: 12, height: 6}
people:
  - {route: [[2, 3], [11, 3]], speed: 1.34, body: legs}
start: {pose: [1.0, 0.6, 0]}
)");
  sim.reset(1);
  std::vector<Circle> c;
  double largest_swing = 0;
  for (int k = 0; k < 30; ++k) {
    sim.step(0, 0);
    sim.crowd().visible_circles(c);
    ASSERT_EQ(c.size(), 2u);
    EXPECT_NEAR(c[0].radius, 0.07, 1e-12);
    const double h = sim.crowd().people()[0].heading;
    const Vec2 apart = c[0].center - c[1].center;
    largest_swing = std::max(largest_swing, std::abs(dot(apart, {std::cos(h), std::sin(h)})));
    EXPECT_NEAR(dot(apart, {-std::sin(h), std::cos(h)}), 0.2, 1e-9);  // side by side
  }
  EXPECT_GT(largest_swing, 0.3);  // the legs part by up to twice leg_swing at this speed
}

TEST(People, FlowsSpawnUpToTheirMaxAndPeopleLeaveAtTheGoal) {
  Simulation sim = make_sim(R"(name: lobby
arena: {width: 16, height: 10}
flows:
  - {from: [[0.5, 1], [1.5, 9]], to: [[14.5, 1], [15.5, 9]], rate: 2.0, max: 6, initial: 3}
start: {pose: [8, 5, 1.57]}
)");
  sim.reset(7);
  EXPECT_EQ(sim.crowd().active_count(), 3);
  int most = 0, ids = 0;
  for (int k = 0; k < 400; ++k) {
    sim.step(0, 0);
    most = std::max(most, sim.crowd().active_count());
    for (const PersonState& p : sim.crowd().people()) ids = std::max(ids, p.id + 1);
  }
  EXPECT_EQ(most, 6);
  EXPECT_GT(ids, 12) << "people left at their goal and others came";
}

TEST(People, TheSameSeedGivesTheSameTrajectoriesAndAnotherSeedOthers) {
  const std::string text = R"(name: drawn
arena: {width: 16, height: 10}
people:
  - {route: [[2, 2], [14, 8]], mode: back, start_jitter: 2, route_jitter: 0.5}
flows:
  - {from: [[0.5, 1], [1.5, 9]], to: [[14.5, 1], [15.5, 9]], rate: 1.0, max: 5, body: legs}
start: {pose: [8, 5, 1.57]}
)";
  auto trace = [&](uint64_t seed) {
    Simulation sim = make_sim(text);
    sim.reset(seed);
    std::vector<double> out;
    for (int k = 0; k < 150; ++k) {
      sim.step(0.3, 0.2);
      for (const PersonState& p : sim.crowd().people())
        if (p.active) out.insert(out.end(), {p.position.x, p.position.y});
      out.insert(out.end(), sim.scan().begin(), sim.scan().end());
    }
    return out;
  };
  const auto a = trace(5), b = trace(5), c = trace(6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(People, AWorldWithoutPeopleHasAnEmptyCrowd) {
  Simulation sim = make_sim("name: empty\narena: {width: 5, height: 5}\nstart: {pose: [2, 2, 0]}\n");
  sim.reset(1);
  sim.step(0.5, 0);
  EXPECT_TRUE(sim.crowd().empty());
  EXPECT_EQ(sim.nearest_person_distance(), std::numeric_limits<double>::infinity());
}

TEST(PeopleSpec, ParsesEveryKey) {
  const WorldSpec w = parse_world(R"(name: full
arena: {width: 10, height: 10}
people:
  - name: walker
    route: [[1, 1], {at: [5, 5], pause: 2}, [9, 1]]
    mode: loop
    speed: [0.8, 1.2]
    radius: 0.22
    start_time: 3
    start_jitter: 1
    route_jitter: 0.3
    reacts: ignore
    body: legs
flows:
  - {name: f, from: [[0, 0], [1, 10]], to: [[9, 0], [10, 10]], both_ways: false, rate: 0.2,
     max: 4, initial: 2, start_time: 5, speed: 1.0, radius: [0.2, 0.25]}
social_force: {relaxation_time: 0.4, factor_social: 3}
)", "full.yaml");
  ASSERT_EQ(w.people.people.size(), 1u);
  const PersonSpec& p = w.people.people[0];
  EXPECT_EQ(p.name, "walker");
  ASSERT_EQ(p.route.size(), 3u);
  EXPECT_EQ(p.route[1].pause, 2.0);
  EXPECT_EQ(p.mode, RouteMode::kLoop);
  EXPECT_EQ(p.speed.lo, 0.8);
  EXPECT_EQ(p.speed.hi, 1.2);
  EXPECT_FALSE(p.speed.normal);
  EXPECT_EQ(p.radius.lo, 0.22);
  EXPECT_EQ(p.reacts, Reaction::kIgnore);
  EXPECT_EQ(p.body, BodyModel::kLegs);
  EXPECT_EQ(p.origin, "full.yaml:4: people.0");
  ASSERT_EQ(w.people.flows.size(), 1u);
  EXPECT_FALSE(w.people.flows[0].both_ways);
  EXPECT_EQ(w.people.flows[0].max, 4);
  EXPECT_EQ(w.people.model.relaxation_time, 0.4);
  EXPECT_EQ(w.people.model.factor_social, 3.0);
  EXPECT_EQ(w.people.capacity(), 5);
  // Defaults: N(1.34, 0.26) clipped to [0.3, 2.0], radius in [0.2, 0.3], yield, disc, once.
  const WorldSpec d = parse_world("name: d\narena: {width: 4, height: 4}\npeople:\n  - {route: [[1, 1]]}\n", "d.yaml");
  const PersonSpec& q = d.people.people[0];
  EXPECT_TRUE(q.speed.normal);
  EXPECT_EQ(q.speed.mean, 1.34);
  EXPECT_EQ(q.speed.sd, 0.26);
  EXPECT_EQ(q.speed.lo, 0.3);
  EXPECT_EQ(q.speed.hi, 2.0);
  EXPECT_EQ(q.radius.lo, 0.2);
  EXPECT_EQ(q.radius.hi, 0.3);
  EXPECT_EQ(q.reacts, Reaction::kYield);
  EXPECT_EQ(q.body, BodyModel::kDisc);
  EXPECT_EQ(q.mode, RouteMode::kOnce);
}

TEST(PeopleSpec, MirrorReflectsRoutesAndFlows) {
  const WorldSpec w = parse_world(R"(name: m
arena: {width: 10, height: 10}
people:
  - {route: [[1, 1], [3, 2]]}
flows:
  - {from: [[0, 0], [1, 10]], to: [[8, 0], [10, 10]]}
mirror: true
)", "m.yaml");
  EXPECT_EQ(w.people.people[0].route[1].at.x, 7.0);
  EXPECT_EQ(w.people.flows[0].from_lo.x, 9.0);
  EXPECT_EQ(w.people.flows[0].to_hi.x, 2.0);
}

TEST(PeopleSpec, EachBadKeyIsOneLineNamingFileLineAndKey) {
  const std::string head = "name: x\narena: {width: 6, height: 6}\nboxes:\n  - {center: [3, 3], size: [1, 1]}\n";
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1]], sped: 1}\n"),
            "bad.yaml:6: people.0.sped: unknown key (did you mean \"people.0.speed\"?)");
  EXPECT_EQ(error_of(head + "people:\n  - {speed: 1}\n"),
            "bad.yaml:6: people.0.route: required: at least one waypoint [x, y]");
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1], [9, 1]]}\n"),
            "bad.yaml:6: people.0.route: point (9, 1) lies outside the arena [0, 6] x [0, 6]");
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1], [3, 3]]}\n"),
            "bad.yaml:6: people.0.route: waypoint 1 (3, 3) lies inside a wall or box");
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1], [1]]}\n"),
            "bad.yaml:6: people.0.route: waypoint 1: expected a point [x, y] or {at: [x, y], pause: s}");
  EXPECT_EQ(error_of(head + "people:\n  - route: [[1, 1], {at: [2, 2], pause: -1}]\n"),
            "bad.yaml:6: people.0.route.1.pause: must be in [0, 10000], got -1");
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1]], speed: 9}\n"),
            "bad.yaml:6: people.0.speed: must lie in [0.05, 3] m/s, got 9");
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1]], radius: [0.3, 0.2]}\n"),
            "bad.yaml:6: people.0.radius: min 0.3 is greater than max 0.2");
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1]], speed: fast}\n"),
            "bad.yaml:6: people.0.speed: expected a number or a range [min, max] in m/s");
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1]], reacts: flee}\n"),
            "bad.yaml:6: people.0.reacts: must be one of yield, ignore, got \"flee\"");
  EXPECT_EQ(error_of(head + "people:\n  - {route: [[1, 1]], mode: twice}\n"),
            "bad.yaml:6: people.0.mode: must be one of once, loop, back, got \"twice\"");
  EXPECT_EQ(error_of(head + "flows:\n  - {to: [[0, 0], [1, 1]]}\n"),
            "bad.yaml:6: flows.0.from: required key is missing");
  EXPECT_EQ(error_of(head + "flows:\n  - {from: [[0, 0], [1, 1]], to: [[5, 5], [7, 7]]}\n"),
            "bad.yaml:6: flows.0.to: point (7, 7) lies outside the arena [0, 6] x [0, 6]");
  EXPECT_EQ(error_of(head + "flows:\n  - {from: [[0, 0], [1, 1]], to: [[5, 5], [6, 6]], rate: 0}\n"),
            "bad.yaml:6: flows.0.rate: must be in [1e-06, 100], got 0");
  EXPECT_EQ(error_of(head + "flows:\n  - {from: [[0, 0], [1, 1]], to: [[5, 5], [6, 6]], max: 2, initial: 3}\n"),
            "bad.yaml:6: flows.0.initial: must be in [0, 2], got 3");
  EXPECT_EQ(error_of(head + "social_force: {relaxation_time: 0}\n"),
            "bad.yaml:5: social_force.relaxation_time: must be in [0.01, 10], got 0");
  EXPECT_EQ(error_of(head + "social_force: {tau: 0.5}\n"),
            "bad.yaml:5: social_force.tau: unknown key");
}

TEST(SocialForce, TheInteractionIsTheModelsWithinTheAtan2sAccuracy) {
  // The force by the formula with libm's atan2 and asin, against interaction_force.
  SocialForceSpec m;
  auto reference = [&](Vec2 p, Vec2 v, Vec2 o, Vec2 vo, double radii) {
    const Vec2 diff = o - p;
    const double d = norm(diff);
    const Vec2 e = (1 / d) * diff;
    const Vec2 D = m.lambda * (v - vo) + e;
    const Vec2 t = (1 / norm(D)) * D;
    double theta = std::atan2(t.x * e.y - t.y * e.x, dot(t, e));
    const double sign = theta > 0 ? 1.0 : -1.0;
    theta = sign * std::max(0.0, std::abs(theta) - std::asin(std::min(1.0, radii / d)));
    const double b = m.gamma * norm(D), gap = std::max(0.0, d - radii);
    const double slow = -std::exp(-gap / b - std::pow(m.n_prime * b * theta, 2));
    const double turn = -sign * std::exp(-gap / b - std::pow(m.n * b * theta, 2));
    return m.factor_social * (slow * t + turn * Vec2{-t.y, t.x});
  };
  cdds::Rng rng(3);
  for (int k = 0; k < 2000; ++k) {
    const Vec2 p{rng.uniform(-1, 1), rng.uniform(-1, 1)}, o{rng.uniform(-6, 6), rng.uniform(-6, 6)};
    const Vec2 v{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)}, vo{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)};
    const double radii = rng.uniform(0.0, 0.6);
    if (norm(o - p) < 0.05) continue;
    const Vec2 a = interaction_force(m, p, v, o, vo, radii), b = reference(p, v, o, vo, radii);
    // Left out: beyond social_range, or below exp(-9) of the weight (then |b| < 2.1 * 1.2e-4).
    ASSERT_LT(norm(a - b), 3e-3 * (1 + norm(b))) << k;
  }
}

TEST(SocialForce, TheForceBetweenTwoPeopleIsOneForceAndItsOpposite) {
  SocialForceSpec m;
  cdds::Rng rng(5);
  for (int k = 0; k < 500; ++k) {
    const Vec2 p{rng.uniform(-3, 3), rng.uniform(-3, 3)}, q{rng.uniform(-3, 3), rng.uniform(-3, 3)};
    const Vec2 v{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)}, w{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)};
    const Vec2 a = interaction_force(m, p, v, q, w, 0.5), b = interaction_force(m, q, w, p, v, 0.5);
    ASSERT_LT(norm(a + b), 1e-12 * (1 + norm(a))) << k;
  }
}

TEST(People, APersonPressingOnTheBackOfAMovingChairIsOneContactOfTheirs) {
  Simulation sim = make_sim(R"(name: behind
arena: {width: 30, height: 4}
people:
  - {route: [[0.5, 2], [29, 2]], speed: 1.5, radius: 0.25, reacts: ignore}
start: {pose: [2.5, 2, 0]}
)");
  sim.reset(1);
  for (int k = 0; k < 150; ++k) {
    sim.step(0.4, 0);  // slower than the person, away from them
    ASSERT_FALSE(sim.collided()) << "step " << k;
  }
  EXPECT_EQ(sim.crowd().person_caused_contacts(), 1);
  EXPECT_EQ(sim.nearest_person_distance(), 0.0);  // still pressing on it
}

TEST(People, StandingPeopleKeepTheirPlacesAndStepBackWhenPushed) {
  // Two people talking 0.6 m apart do not drift apart; a yielding one the chair drives past
  // makes room and then goes back to their spot.
  Simulation sim = make_sim(R"(name: standing
arena: {width: 12, height: 6}
people:
  - {route: [[3, 4.0]], radius: 0.25}
  - {route: [[3.6, 4.0]], radius: 0.25}
  - {route: [[7, 3.45]], radius: 0.25, reacts: yield}
start: {pose: [1.5, 3, 0]}
)");
  sim.reset(1);
  double pushed = 0;
  for (int k = 0; k < 300; ++k) {
    sim.step(k < 160 ? 0.5 : 0.0, 0);
    pushed = std::max(pushed, norm(sim.crowd().people()[2].position - Vec2{7, 3.45}));
    ASSERT_FALSE(sim.collided()) << "step " << k;
  }
  const auto& ps = sim.crowd().people();
  EXPECT_LT(norm(ps[0].position - Vec2{3, 4.0}), 0.01);
  EXPECT_LT(norm(ps[1].position - Vec2{3.6, 4.0}), 0.01);
  EXPECT_GT(pushed, 0.2) << "they made room for the chair";
  EXPECT_LT(norm(ps[2].position - Vec2{7, 3.45}), 0.05) << "and went back";
}
