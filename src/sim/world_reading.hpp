// Internal to cdds_sim: the readers the world file's sections share (points, ranges, regions,
// lengths), each failing with file:line: key, and the people sections' parser.
#pragma once

#include <cmath>
#include <sstream>
#include <string>

#include "cdds/io/yaml_reader.hpp"
#include "cdds/sim/world_spec.hpp"

namespace cdds::sim::detail {

inline std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

inline bool read_pair(const YAML::Node& n, double& a, double& b) {
  if (!n.IsSequence() || n.size() != 2) return false;
  try {
    a = n[0].as<double>();
    b = n[1].as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  return std::isfinite(a) && std::isfinite(b);
}

// A point [x, y]; `required` or else `def`.
inline Vec2 read_point(io::MapReader& r, const std::string& key, bool required, Vec2 def = {}) {
  const YAML::Node n = r.raw(key);
  if (!n.IsDefined() || n.IsNull()) {
    if (required) r.fail(key, "required key is missing");
    return def;
  }
  Vec2 p;
  if (!read_pair(n, p.x, p.y)) r.fail(key, "expected a point [x, y] in metres");
  return p;
}

// A range [lo, hi] with lo <= hi.
inline void read_range(io::MapReader& r, const std::string& key, double& lo, double& hi) {
  const YAML::Node n = r.raw(key);
  if (!n.IsDefined() || n.IsNull()) return;
  if (!read_pair(n, lo, hi)) r.fail(key, "expected a range [min, max]");
  if (lo > hi) r.fail(key, "min " + num(lo) + " is greater than max " + num(hi));
}

// A region [[x0, y0], [x1, y1]] with x0 < x1, y0 < y1.
inline bool read_region(io::MapReader& r, const std::string& key, Vec2& lo, Vec2& hi) {
  const YAML::Node n = r.raw(key);
  if (!n.IsDefined() || n.IsNull()) return false;
  if (!n.IsSequence() || n.size() != 2 || !read_pair(n[0], lo.x, lo.y) ||
      !read_pair(n[1], hi.x, hi.y))
    r.fail(key, "expected a region [[x0, y0], [x1, y1]]");
  if (!(lo.x < hi.x && lo.y < hi.y))
    r.fail(key, "the first corner must be below and left of the second");
  return true;
}

inline double positive(io::MapReader& r, const std::string& key, double def) {
  const double v = r.get<double>(key, def);
  if (!(v > 0) || !std::isfinite(v)) r.fail(key, "must be a positive length, got " + num(v));
  return v;
}

inline bool in_arena(const WorldSpec& w, Vec2 p) {
  return p.x >= 0 && p.x <= w.width && p.y >= 0 && p.y <= w.height;
}

inline void check_in_arena(io::MapReader& r, const std::string& key, const WorldSpec& w, Vec2 p) {
  if (!in_arena(w, p))
    r.fail(key, "point (" + num(p.x) + ", " + num(p.y) + ") lies outside the arena [0, " +
                    num(w.width) + "] x [0, " + num(w.height) + "]");
}

// The `people:`, `flows:` and `social_force:` sections (src/sim/people_spec.cpp), read after the
// obstacles are derived.
void parse_people(io::MapReader& root, WorldSpec& w);

}  // namespace cdds::sim::detail
