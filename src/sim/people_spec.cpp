// The world file's `people:`, `flows:` and `social_force:` sections (worlds/README.md, "People"),
// read strictly: every bad key is one error naming file:line: key.
#include "cdds/sim/people_spec.hpp"

#include <string>

#include "cdds/io/yaml_reader.hpp"
#include "world_reading.hpp"

namespace cdds::sim::detail {

namespace {

using io::MapReader;

// `key: v` (fixed) or `key: [lo, hi]` (drawn uniformly), each in [min, max]; absent: `def`.
Draw read_draw(MapReader& r, const std::string& key, const Draw& def, double min, double max,
               const std::string& unit) {
  const YAML::Node n = r.raw(key);
  if (!n.IsDefined() || n.IsNull()) return def;
  Draw d;
  if (n.IsSequence()) {
    read_range(r, key, d.lo, d.hi);
  } else {
    try {
      d.lo = d.hi = n.as<double>();
    } catch (const YAML::Exception&) {
      r.fail(key, "expected a number or a range [min, max] in " + unit);
    }
  }
  if (!(d.lo >= min && d.hi <= max))
    r.fail(key, "must lie in [" + num(min) + ", " + num(max) + "] " + unit + ", got " +
                    (d.lo == d.hi ? num(d.lo) : "[" + num(d.lo) + ", " + num(d.hi) + "]"));
  return d;
}

Reaction read_reaction(MapReader& r) {
  return r.get_choice("reacts", "yield", {"yield", "ignore"}) == "yield" ? Reaction::kYield
                                                                          : Reaction::kIgnore;
}

BodyModel read_body(MapReader& r) {
  return r.get_choice("body", "disc", {"disc", "legs"}) == "disc" ? BodyModel::kDisc
                                                                   : BodyModel::kLegs;
}

void check_free(MapReader& r, const std::string& key, const WorldSpec& w, Vec2 p,
                const std::string& what) {
  check_in_arena(r, key, w, p);
  if (w.point_in_obstacle(p))
    r.fail(key, what + " (" + num(p.x) + ", " + num(p.y) + ") lies inside a wall or box");
}

void parse_route(MapReader& e, const WorldSpec& w, PersonSpec& ps) {
  const YAML::Node seq = e.sequence("route");
  if (seq.size() == 0) e.fail("route", "required: at least one waypoint [x, y]");
  for (size_t i = 0; i < seq.size(); ++i) {
    Waypoint wp;
    const std::string what = "waypoint " + std::to_string(i);
    if (seq[i].IsMap()) {
      MapReader m = e.element("route", seq, i);
      wp.at = read_point(m, "at", true);
      wp.pause = m.get_in<double>("pause", 0.0, 0.0, 1e4);
      check_free(m, "at", w, wp.at, what);
      m.finish();
    } else {
      if (!read_pair(seq[i], wp.at.x, wp.at.y))
        e.fail("route", what + ": expected a point [x, y] or {at: [x, y], pause: s}");
      check_free(e, "route", w, wp.at, what);
    }
    ps.route.push_back(wp);
  }
}

void parse_persons(MapReader& r, WorldSpec& w) {
  const YAML::Node seq = r.sequence("people");
  for (size_t i = 0; i < seq.size(); ++i) {
    MapReader e = r.element("people", seq, i);
    PersonSpec ps;
    ps.name = e.get<std::string>("name", "person" + std::to_string(i));
    ps.origin = r.doc().origin("people." + std::to_string(i), seq[i]);
    parse_route(e, w, ps);
    const std::string mode = e.get_choice("mode", "once", {"once", "loop", "back"});
    ps.mode = mode == "once" ? RouteMode::kOnce : mode == "loop" ? RouteMode::kLoop : RouteMode::kBack;
    ps.speed = read_draw(e, "speed", default_walking_speed(), 0.05, 3.0, "m/s");
    ps.radius = read_draw(e, "radius", default_person_radius(), 0.05, 1.0, "m");
    ps.start_time = e.get_in<double>("start_time", 0.0, 0.0, 1e5);
    ps.start_jitter = e.get_in<double>("start_jitter", 0.0, 0.0, 1e5);
    ps.route_jitter = e.get_in<double>("route_jitter", 0.0, 0.0, 10.0);
    ps.reacts = read_reaction(e);
    ps.body = read_body(e);
    e.finish();
    w.people.people.push_back(ps);
  }
}

void parse_flows(MapReader& r, WorldSpec& w) {
  const YAML::Node seq = r.sequence("flows");
  for (size_t i = 0; i < seq.size(); ++i) {
    MapReader e = r.element("flows", seq, i);
    FlowSpec f;
    f.name = e.get<std::string>("name", "flow" + std::to_string(i));
    if (!read_region(e, "from", f.from_lo, f.from_hi)) e.fail("from", "required key is missing");
    if (!read_region(e, "to", f.to_lo, f.to_hi)) e.fail("to", "required key is missing");
    for (const char* key : {"from", "to"}) {
      const bool from = std::string(key) == "from";
      check_in_arena(e, key, w, from ? f.from_lo : f.to_lo);
      check_in_arena(e, key, w, from ? f.from_hi : f.to_hi);
    }
    f.both_ways = e.get<bool>("both_ways", true);
    f.rate = e.get_in<double>("rate", 0.5, 1e-6, 100.0);
    f.max = e.get_in<int>("max", 10, 1, 500);
    f.initial = e.get_in<int>("initial", 0, 0, f.max);
    f.start_time = e.get_in<double>("start_time", 0.0, 0.0, 1e5);
    f.speed = read_draw(e, "speed", default_walking_speed(), 0.05, 3.0, "m/s");
    f.radius = read_draw(e, "radius", default_person_radius(), 0.05, 1.0, "m");
    f.reacts = read_reaction(e);
    f.body = read_body(e);
    e.finish();
    w.people.flows.push_back(f);
  }
}

void parse_model(MapReader& r, WorldSpec& w) {
  MapReader m = r.map("social_force");
  SocialForceSpec& s = w.people.model;
  s.relaxation_time = m.get_in<double>("relaxation_time", s.relaxation_time, 0.01, 10.0);
  s.factor_desired = m.get_in<double>("factor_desired", s.factor_desired, 0.0, 100.0);
  s.factor_social = m.get_in<double>("factor_social", s.factor_social, 0.0, 100.0);
  s.factor_obstacle = m.get_in<double>("factor_obstacle", s.factor_obstacle, 0.0, 1000.0);
  s.sigma_obstacle = m.get_in<double>("sigma_obstacle", s.sigma_obstacle, 0.01, 10.0);
  s.obstacle_range = m.get_in<double>("obstacle_range", s.obstacle_range, 0.0, 100.0);
  s.detour = m.get_in<double>("detour", s.detour, 0.0, 10.0);
  s.lambda = m.get_in<double>("lambda", s.lambda, 0.0, 100.0);
  s.gamma = m.get_in<double>("gamma", s.gamma, 0.01, 10.0);
  s.n = m.get_in<double>("n", s.n, 0.0, 100.0);
  s.n_prime = m.get_in<double>("n_prime", s.n_prime, 0.0, 100.0);
  s.social_range = m.get_in<double>("social_range", s.social_range, 0.0, 100.0);
  s.period = m.get_in<double>("period", s.period, 0.001, 1.0);
  s.waypoint_radius = m.get_in<double>("waypoint_radius", s.waypoint_radius, 0.01, 10.0);
  s.max_speed_factor = m.get_in<double>("max_speed_factor", s.max_speed_factor, 1.0, 10.0);
  s.stride = m.get_in<double>("stride", s.stride, 0.1, 10.0);
  s.leg_radius = m.get_in<double>("leg_radius", s.leg_radius, 0.01, 0.5);
  s.leg_spread = m.get_in<double>("leg_spread", s.leg_spread, 0.0, 0.5);
  s.leg_swing = m.get_in<double>("leg_swing", s.leg_swing, 0.0, 1.0);
  m.finish();
}

}  // namespace

void parse_people(io::MapReader& root, WorldSpec& w) {
  parse_persons(root, w);
  parse_flows(root, w);
  parse_model(root, w);
}

}  // namespace cdds::sim::detail
