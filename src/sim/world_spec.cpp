#include "cdds/sim/world_spec.hpp"

#include <cmath>
#include <sstream>

#include "cdds/io/yaml_reader.hpp"
#include "world_reading.hpp"

namespace cdds::sim {

namespace {

using io::MapReader;
using detail::check_in_arena;
using detail::in_arena;
using detail::num;
using detail::positive;
using detail::read_pair;
using detail::read_point;
using detail::read_range;
using detail::read_region;

double dist(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

// The rectangle covering segment a..b with `thickness`, extended by `cap_a`/`cap_b` beyond ends.
Rect segment_rect(Vec2 a, Vec2 b, double thickness, double cap_a, double cap_b) {
  const double len = dist(a, b);
  const double ux = (b.x - a.x) / len, uy = (b.y - a.y) / len;
  const Vec2 s{a.x - cap_a * ux, a.y - cap_a * uy};
  const Vec2 e{b.x + cap_b * ux, b.y + cap_b * uy};
  Rect rc;
  rc.center = {(s.x + e.x) / 2, (s.y + e.y) / 2};
  rc.half_w = (len + cap_a + cap_b) / 2;
  rc.half_h = thickness / 2;
  rc.angle = std::atan2(uy, ux);
  return rc;
}

Rect read_rect(MapReader& e) {
  Rect rc;
  rc.center = read_point(e, "center", true);
  const YAML::Node sz = e.raw("size");
  if (!sz.IsDefined() || sz.IsNull()) e.fail("size", "required key is missing");
  double w = 0, h = 0;
  if (!read_pair(sz, w, h)) e.fail("size", "expected [width, height] in metres");
  if (!(w > 0 && h > 0)) e.fail("size", "width and height must be positive");
  rc.half_w = w / 2;
  rc.half_h = h / 2;
  rc.angle = e.get<double>("angle", 0.0);
  return rc;
}

// `surface: opaque | glass` (default opaque): whether the LiDAR sees through it.
bool read_glass(MapReader& e) {
  return e.get_choice("surface", "opaque", {"opaque", "glass"}) == "glass";
}

void parse_walls(MapReader& r, WorldSpec& w) {
  const YAML::Node seq = r.sequence("walls");
  for (size_t i = 0; i < seq.size(); ++i) {
    MapReader e = r.element("walls", seq, i);
    if (e.has("center") || e.has("size")) {
      w.rect_walls.push_back(read_rect(e));
      w.rect_wall_glass.push_back(read_glass(e));
    } else {
      WallSpec ws;
      ws.from = read_point(e, "from", true);
      ws.to = read_point(e, "to", true);
      ws.thickness = positive(e, "thickness", 0.1);
      if (dist(ws.from, ws.to) < 1e-9) e.fail("to", "a wall needs two distinct end points");
      ws.glass = read_glass(e);
      w.walls.push_back(ws);
    }
    e.finish();
  }
}

void parse_boxes(MapReader& r, WorldSpec& w) {
  const YAML::Node seq = r.sequence("boxes");
  for (size_t i = 0; i < seq.size(); ++i) {
    MapReader e = r.element("boxes", seq, i);
    w.boxes.push_back(read_rect(e));
    w.box_glass.push_back(read_glass(e));
    e.finish();
  }
}

void parse_doors(MapReader& r, WorldSpec& w) {
  const YAML::Node seq = r.sequence("doors");
  for (size_t i = 0; i < seq.size(); ++i) {
    MapReader e = r.element("doors", seq, i);
    DoorSpec d;
    d.name = e.get<std::string>("name", "door" + std::to_string(i));
    d.from = read_point(e, "from", true);
    d.to = read_point(e, "to", true);
    const double len = dist(d.from, d.to);
    if (len < 1e-9) e.fail("to", "a door's wall needs two distinct end points");
    d.at = read_point(e, "at", false, {(d.from.x + d.to.x) / 2, (d.from.y + d.to.y) / 2});
    if (e.raw("width").IsSequence()) {
      read_range(e, "width", d.width, d.width_max);
      if (!(d.width > 0)) e.fail("width", "must be a positive length, got " + num(d.width));
    } else {
      d.width = d.width_max = positive(e, "width", 0.81);
    }
    d.thickness = positive(e, "thickness", 0.1);
    d.glass = read_glass(e);
    const double ux = (d.to.x - d.from.x) / len, uy = (d.to.y - d.from.y) / len;
    const double s = (d.at.x - d.from.x) * ux + (d.at.y - d.from.y) * uy;
    const double off = -(d.at.x - d.from.x) * uy + (d.at.y - d.from.y) * ux;
    if (std::abs(off) > 1e-6) e.fail("at", "the door centre is " + num(off) + " m off its wall");
    if (s - d.width_max / 2 < -1e-9 || s + d.width_max / 2 > len + 1e-9)
      e.fail("width", "a door " + num(d.width_max) + " m wide centred " + num(s) +
                          " m along its wall does not fit the wall (" + num(len) + " m long)");
    w.doors.push_back(d);
    e.finish();
  }
}

void parse_random_boxes(MapReader& r, WorldSpec& w) {
  MapReader rb = r.map("random_boxes");
  RandomBoxesSpec& s = w.random_boxes;
  s.region_lo = {0, 0};
  s.region_hi = {w.width, w.height};
  if (rb.has("count")) {
    const auto c = rb.get<std::vector<int>>("count", {});
    if (c.size() != 2) rb.fail("count", "expected [min, max]");
    if (c[0] < 0 || c[0] > c[1] || c[1] > 1000)
      rb.fail("count", "expected 0 <= min <= max <= 1000");
    s.count_min = c[0];
    s.count_max = c[1];
  }
  read_range(rb, "size", s.size_min, s.size_max);
  if (!(s.size_min > 0)) rb.fail("size", "box sizes must be positive");
  read_range(rb, "angle", s.angle_min, s.angle_max);
  if (read_region(rb, "region", s.region_lo, s.region_hi)) {
    check_in_arena(rb, "region", w, s.region_lo);
    check_in_arena(rb, "region", w, s.region_hi);
  }
  s.clearance_start = rb.get_in<double>("clearance_start", 1.0, 0.0, 1e3);
  s.clearance_route = rb.get_in<double>("clearance_route", 0.6, 0.0, 1e3);
  s.spacing = rb.get_in<double>("spacing", 0.0, 0.0, 1e3);
  s.max_attempts = rb.get_in<int>("max_attempts", 100, 1, 100000);
  rb.finish();
}

void parse_start(MapReader& r, WorldSpec& w) {
  MapReader st = r.map("start");
  w.start_origin = r.doc().origin("start", r.doc().root()["start"]);
  StartSpec& s = w.start;
  if (st.has("pose") && st.has("region")) st.fail("region", "give either pose or region, not both");
  if (st.has("region")) {
    s.fixed = false;
    read_region(st, "region", s.region_lo, s.region_hi);
    check_in_arena(st, "region", w, s.region_lo);
    check_in_arena(st, "region", w, s.region_hi);
    read_range(st, "heading", s.heading_lo, s.heading_hi);
  } else {
    if (st.has("pose")) {
      const auto p = st.get<std::vector<double>>("pose", {});
      if (p.size() != 3) st.fail("pose", "expected [x, y, theta] (m, m, rad)");
      s.pose = {p[0], p[1], p[2]};
    }
    const Vec2 o{s.pose.x, s.pose.y};
    check_in_arena(st, "pose", w, o);
    if (w.point_in_obstacle(o)) st.fail("pose", "the start pose lies inside a wall or box");
  }
  st.finish();
}

void parse_route_and_goal(MapReader& r, WorldSpec& w) {
  const YAML::Node seq = r.sequence("route");
  for (size_t i = 0; i < seq.size(); ++i) {
    Vec2 p;
    if (!read_pair(seq[i], p.x, p.y))
      r.fail("route", "waypoint " + std::to_string(i) + ": expected a point [x, y]");
    if (!in_arena(w, p))
      r.fail("route", "waypoint " + std::to_string(i) + " lies outside the arena");
    w.route.push_back(p);
  }
  MapReader g = r.map("goal");
  if (g.has("center") && g.has("region")) g.fail("region", "give either center or region");
  if (g.has("center")) {
    w.goal.kind = GoalSpec::Kind::kDisc;
    w.goal.center = read_point(g, "center", true);
    check_in_arena(g, "center", w, w.goal.center);
    w.goal.radius = positive(g, "radius", 0.5);
  } else if (g.has("region")) {
    w.goal.kind = GoalSpec::Kind::kRect;
    read_region(g, "region", w.goal.lo, w.goal.hi);
  }
  g.finish();
}

void derive_obstacles(WorldSpec& w) {
  if (w.boundary_walls) {
    const double t = w.boundary_thickness, W = w.width, H = w.height;
    w.obstacles.push_back({{W / 2, -t / 2}, W / 2 + t, t / 2, 0});
    w.obstacles.push_back({{W / 2, H + t / 2}, W / 2 + t, t / 2, 0});
    w.obstacles.push_back({{-t / 2, H / 2}, t / 2, H / 2, 0});
    w.obstacles.push_back({{W + t / 2, H / 2}, t / 2, H / 2, 0});
  }
  w.obstacle_glass.assign(w.obstacles.size(), 0);
  for (const auto& ws : w.walls) {
    w.obstacles.push_back(segment_rect(ws.from, ws.to, ws.thickness, ws.thickness / 2,
                                       ws.thickness / 2));
    w.obstacle_glass.push_back(ws.glass);
  }
  for (const auto& d : w.doors)
    for (const Rect& rc : door_pieces(d, d.width)) {
      (d.random_width() ? w.narrowest_door_pieces : w.obstacles).push_back(rc);
      if (!d.random_width()) w.obstacle_glass.push_back(d.glass);
    }
  for (size_t i = 0; i < w.rect_walls.size(); ++i) {
    w.obstacles.push_back(w.rect_walls[i]);
    w.obstacle_glass.push_back(w.rect_wall_glass[i]);
  }
  for (size_t i = 0; i < w.boxes.size(); ++i) {
    w.obstacles.push_back(w.boxes[i]);
    w.obstacle_glass.push_back(w.box_glass[i]);
  }
}

// The world reflected about its vertical centre line x = width / 2: every point's x becomes
// width - x, every angle theta becomes pi - theta (headings) or -theta (rectangles), so a left
// turn becomes a right turn. The derived obstacles are derived again.
void mirror_x(WorldSpec& w) {
  const double W = w.width;
  auto flip = [W](Vec2& p) { p.x = W - p.x; };
  auto flip_rect = [&](Rect& r) {
    flip(r.center);
    r.angle = -r.angle;
  };
  auto flip_region = [W](Vec2& lo, Vec2& hi) {
    const double lo_x = lo.x;
    lo.x = W - hi.x;
    hi.x = W - lo_x;
  };
  for (auto& ws : w.walls) {
    flip(ws.from);
    flip(ws.to);
  }
  for (auto& r : w.rect_walls) flip_rect(r);
  for (auto& r : w.boxes) flip_rect(r);
  for (auto& d : w.doors) {
    flip(d.from);
    flip(d.to);
    flip(d.at);
  }
  RandomBoxesSpec& rb = w.random_boxes;
  flip_region(rb.region_lo, rb.region_hi);
  const double angle_min = rb.angle_min;
  rb.angle_min = -rb.angle_max;
  rb.angle_max = -angle_min;
  StartSpec& st = w.start;
  st.pose.x = W - st.pose.x;
  st.pose.theta = std::atan2(std::sin(M_PI - st.pose.theta), std::cos(M_PI - st.pose.theta));
  flip_region(st.region_lo, st.region_hi);
  const double heading_lo = st.heading_lo;  // a range, so not wrapped to [-pi, pi]
  st.heading_lo = M_PI - st.heading_hi;
  st.heading_hi = M_PI - heading_lo;
  for (auto& p : w.route) flip(p);
  for (auto& person : w.people.people)
    for (auto& wp : person.route) flip(wp.at);
  for (auto& f : w.people.flows) {
    flip_region(f.from_lo, f.from_hi);
    flip_region(f.to_lo, f.to_hi);
  }
  flip(w.goal.center);
  flip_region(w.goal.lo, w.goal.hi);
  w.obstacles.clear();
  w.narrowest_door_pieces.clear();
  derive_obstacles(w);
}

WorldSpec parse_doc(const io::YamlDoc& doc) {
  WorldSpec w;
  w.file = doc.file();
  MapReader r(doc, doc.root(), "");
  w.name = r.require<std::string>("name");
  MapReader a = r.map("arena");
  if (!r.has("arena")) r.fail("arena", "required key is missing");
  w.width = a.require<double>("width");
  if (!(w.width > 0 && w.width <= 1000)) a.fail("width", "must be in (0, 1000] m, got " + num(w.width));
  w.height = a.require<double>("height");
  if (!(w.height > 0 && w.height <= 1000))
    a.fail("height", "must be in (0, 1000] m, got " + num(w.height));
  w.boundary_walls = a.get<bool>("boundary_walls", true);
  w.boundary_thickness = positive(a, "wall_thickness", 0.1);
  a.finish();
  parse_walls(r, w);
  parse_boxes(r, w);
  parse_doors(r, w);
  derive_obstacles(w);
  parse_random_boxes(r, w);
  parse_start(r, w);
  parse_route_and_goal(r, w);
  detail::parse_people(r, w);
  if (r.get<bool>("mirror", false)) mirror_x(w);
  r.raw("eval");  // the evaluation's section (cdds::eval reads it), not the simulator's
  r.finish();
  return w;
}

}  // namespace

bool GoalSpec::contains(Vec2 p) const {
  switch (kind) {
    case Kind::kDisc: return dist(p, center) <= radius;
    case Kind::kRect: return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y;
    case Kind::kNone: break;
  }
  return false;
}

std::vector<Rect> door_pieces(const DoorSpec& d, double width) {
  const double len = dist(d.from, d.to);
  const double ux = (d.to.x - d.from.x) / len, uy = (d.to.y - d.from.y) / len;
  const double s = (d.at.x - d.from.x) * ux + (d.at.y - d.from.y) * uy;
  const Vec2 g0{d.from.x + (s - width / 2) * ux, d.from.y + (s - width / 2) * uy};
  const Vec2 g1{d.from.x + (s + width / 2) * ux, d.from.y + (s + width / 2) * uy};
  std::vector<Rect> out;
  if (dist(d.from, g0) > 1e-9) out.push_back(segment_rect(d.from, g0, d.thickness, d.thickness / 2, 0));
  if (dist(g1, d.to) > 1e-9) out.push_back(segment_rect(g1, d.to, d.thickness, 0, d.thickness / 2));
  return out;
}

bool WorldSpec::point_in_obstacle(Vec2 p) const {
  for (const auto& o : obstacles)
    if (o.contains(p)) return true;
  for (const auto& o : narrowest_door_pieces)
    if (o.contains(p)) return true;
  return false;
}

WorldSpec load_world(const std::string& path, const std::vector<std::string>& overrides) {
  io::YamlDoc doc = io::YamlDoc::load_file(path);
  for (const auto& o : overrides) doc.apply_override(o);
  return parse_doc(doc);
}

WorldSpec parse_world(const std::string& text, const std::string& name,
                      const std::vector<std::string>& overrides) {
  io::YamlDoc doc = io::YamlDoc::from_string(text, name);
  for (const auto& o : overrides) doc.apply_override(o);
  return parse_doc(doc);
}

}  // namespace cdds::sim
