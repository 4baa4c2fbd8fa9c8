// A world file (worlds/*.yaml, schema in worlds/README.md) parsed once into an immutable
// WorldSpec. The simulator builds its Box2D world from it at every reset; parallel simulations
// share one WorldSpec. All lengths in metres, angles in radians, world frame as in geometry.hpp.
#pragma once

#include <string>
#include <vector>

#include "cdds/sim/geometry.hpp"
#include "cdds/sim/people_spec.hpp"

namespace cdds::sim {

// A straight wall from `from` to `to`, `thickness` wide, extended by thickness/2 beyond both ends
// (square caps) so that walls meeting at a point close the corner.
struct WallSpec {
  Vec2 from;               // m
  Vec2 to;                 // m
  double thickness = 0.1;  // m, default 0.1
  bool glass = false;      // `surface: glass`: the LiDAR sees through it; default opaque
};

// A wall from..to with a gap of `width` centred at `at` (the door). The gap edges are not capped:
// the free opening along the wall is exactly `width`. A door written `width: [min, max]` has
// width = min and width_max = max, and the simulator draws its width uniformly in [min, max] at
// every reset (domain randomisation for training).
struct DoorSpec {
  std::string name;        // for reports; default "door<i>"
  Vec2 from;               // m, wall start
  Vec2 to;                 // m, wall end
  Vec2 at;                 // m, centre of the gap (on the wall); default the wall's midpoint
  double width = 0.81;     // m, free width of the gap (the narrowest, if drawn); default 0.81
  double width_max = 0.81; // m, the widest drawn; == width for a fixed door (the default)
  double thickness = 0.1;  // m, wall thickness; default 0.1
  bool glass = false;      // `surface: glass`: the LiDAR sees through its pieces; default opaque

  bool random_width() const { return width_max > width; }
};

// The wall pieces (0, 1 or 2 rectangles) of door `d` with a gap of `width` m.
std::vector<Rect> door_pieces(const DoorSpec& d, double width);

// Boxes re-placed at random at every reset. A box is rejected (and redrawn, up to max_attempts
// times, then dropped) if it overlaps a static obstacle or another box, comes closer than
// clearance_start to the chair's start footprint, or closer than clearance_route to the route.
struct RandomBoxesSpec {
  int count_min = 0;             // boxes per episode, drawn uniformly in [count_min, count_max]
  int count_max = 0;             // default 0 (no random boxes)
  double size_min = 0.3;         // m, each side drawn uniformly in [size_min, size_max]; 0.3
  double size_max = 0.6;         // m, default 0.6
  double angle_min = 0;          // rad, rotation drawn uniformly in [angle_min, angle_max]; 0
  double angle_max = 0;          // rad, default 0 (axis aligned)
  Vec2 region_lo;                // m, box centres lie in [region_lo, region_hi]; default arena
  Vec2 region_hi;                // m
  double clearance_start = 1.0;  // m, min distance box <-> start footprint; default 1.0
  double clearance_route = 0.6;  // m, min distance box <-> route polyline; default 0.6
  double spacing = 0.0;          // m, min distance box <-> other obstacles; default 0
  int max_attempts = 100;        // draws per box before it is dropped; default 100

  // Whether any box is placed at a reset.
  bool enabled() const { return count_max > 0; }
};

// Either a fixed pose or a region (and heading range) the start pose is drawn from at reset.
struct StartSpec {
  bool fixed = true;          // true: `pose`; false: drawn from region/heading
  Pose pose{1.0, 1.0, 0.0};   // m, m, rad; default (1, 1, 0)
  Vec2 region_lo;             // m, region of point O when !fixed
  Vec2 region_hi;             // m
  double heading_lo = -M_PI;  // rad, heading range when !fixed; default [-pi, pi]
  double heading_hi = M_PI;   // rad
};

// The goal region: a disc (center, radius) or an axis-aligned rectangle (region).
struct GoalSpec {
  enum class Kind { kNone, kDisc, kRect };
  Kind kind = Kind::kNone;  // default: no goal
  Vec2 center;              // m, disc centre
  double radius = 0;        // m, disc radius
  Vec2 lo;                  // m, rectangle corners
  Vec2 hi;                  // m
  bool contains(Vec2 p) const;
};

struct WorldSpec {
  std::string name;               // the world's name (required)
  std::string file;               // the file it was read from
  double width = 0;               // m, arena width (x extent), required
  double height = 0;              // m, arena height (y extent), required
  bool boundary_walls = true;     // walls around the arena (outside it); default true
  double boundary_thickness = 0.1;  // m, default 0.1
  std::vector<WallSpec> walls;    // segment walls, as written
  std::vector<Rect> rect_walls;   // rectangle walls, as written
  std::vector<Rect> boxes;        // static boxes, as written
  // Per rectangle wall and box: `surface: glass` (the LiDAR sees through it), as written
  std::vector<char> rect_wall_glass, box_glass;
  std::vector<DoorSpec> doors;    // doors, as written
  RandomBoxesSpec random_boxes;   // per-episode boxes
  StartSpec start;                // start pose
  std::vector<Vec2> route;        // m, user route waypoints (may be empty)
  GoalSpec goal;                  // goal region (may be none)
  PeopleSpec people;              // people on routes and flows (cdds/sim/people_spec.hpp); none

  // Derived: every static obstacle as a rectangle (boundary walls, walls, door wall pieces,
  // rectangle walls, boxes), in that order. The pieces of doors of random width are not here:
  // the simulator places them at every reset.
  std::vector<Rect> obstacles;
  // Derived: per obstacle, whether it is glass (returns nothing to the LiDAR; the chair still
  // hits it). The boxes are the last boxes.size() obstacles.
  std::vector<char> obstacle_glass;
  // Derived: the pieces of the doors of random width at their narrowest, for what must hold at
  // every width (load-time checks, drawing, the simulator before its first reset).
  std::vector<Rect> narrowest_door_pieces;
  // Where the start was declared ("file:line: start"), for errors found when the chair's
  // footprint is known (Simulation).
  std::string start_origin;

  // True if p lies inside or on any static obstacle, or inside a door of random width at its
  // narrowest.
  bool point_in_obstacle(Vec2 p) const;
};

// A world file's top-level `mirror: true` (default false) reflects the whole world about
// x = width / 2 after reading it (walls, doors, boxes, random-box region, start, route, goal;
// headings theta -> pi - theta): the same place with every turn the other way round. With an
// override (`mirror=true`) it turns any world into its mirror image.
//
// Parses a world file strictly; `overrides` are "key.path=value" strings applied before reading
// (YamlDoc::apply_override), e.g. "doors.0.width=0.9". Errors are InputErrors naming
// file:line: key (or --set key).
WorldSpec load_world(const std::string& path, const std::vector<std::string>& overrides = {});
// The same from text (`name` stands for the file in messages); used by tests.
WorldSpec parse_world(const std::string& text, const std::string& name,
                      const std::vector<std::string>& overrides = {});

}  // namespace cdds::sim
