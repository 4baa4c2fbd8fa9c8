// Plain 2D geometry shared by the world description and the simulator. World frame: metres,
// origin at the lower-left corner of the arena, x to the right, y up, angles in radians from +x,
// counter-clockwise.
#pragma once

#include <array>
#include <cmath>

namespace cdds::sim {

struct Vec2 {
  double x = 0;  // m
  double y = 0;  // m
};

inline Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
inline Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
inline Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
inline double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
inline double norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }

// A pose of the chair: position of point O (the barycenter) and heading.
struct Pose {
  double x = 0;      // m
  double y = 0;      // m
  double theta = 0;  // rad, heading from +x, CCW
};

// An oriented rectangle: every static obstacle (wall, wall piece, box) is one.
struct Rect {
  Vec2 center;         // m
  double half_w = 0;   // m, half extent along the rectangle's own x axis
  double half_h = 0;   // m, half extent along its own y axis
  double angle = 0;    // rad, rotation of the rectangle's x axis from the world +x axis

  // Corners in CCW order.
  std::array<Vec2, 4> corners() const {
    const double c = std::cos(angle), s = std::sin(angle);
    const double lx[4] = {-half_w, half_w, half_w, -half_w};
    const double ly[4] = {-half_h, -half_h, half_h, half_h};
    std::array<Vec2, 4> out;
    for (int i = 0; i < 4; ++i)
      out[i] = {center.x + c * lx[i] - s * ly[i], center.y + s * lx[i] + c * ly[i]};
    return out;
  }
  // True if p lies inside or on the rectangle.
  bool contains(Vec2 p) const {
    const double c = std::cos(angle), s = std::sin(angle);
    const double dx = p.x - center.x, dy = p.y - center.y;
    const double u = c * dx + s * dy, v = -s * dx + c * dy;
    return std::abs(u) <= half_w && std::abs(v) <= half_h;
  }
};

}  // namespace cdds::sim
