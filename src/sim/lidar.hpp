// Internal to cdds_sim: the obstacle polygons of an episode and the LiDAR scanner.
#pragma once

#include <box2d/box2d.h>

#include <vector>

#include "cdds/core/rng.hpp"
#include "cdds/sim/chair_spec.hpp"
#include "cdds/sim/crowd.hpp"
#include "cdds/sim/faults.hpp"
#include "cdds/sim/geometry.hpp"

namespace cdds::sim::detail {

// An obstacle in world coordinates (the static body sits at the origin), with its bounding box
// and, once the b2World is built, its fixture.
struct ObstaclePoly {
  b2Vec2 v[4];
  b2Vec2 lo, hi;
  b2Fixture* fixture = nullptr;
  bool glass = false;  // the LiDAR sees through it (surface: glass, LidarFaults::glass_boxes),
                      // except within LidarFaults::glass_return of its normal
  explicit ObstaclePoly(const Rect& r, bool glass = false);
};

// The LiDAR. Each beam is a Box2D ray cast (b2Fixture::RayCast, i.e. b2PolygonShape::RayCast)
// clipped to the nearest hit. Instead of b2World::RayCast's tree walk for every beam, scan() finds
// the candidates once per scan: each obstacle's angular span seen from the sensor gives the beams
// that can hit it, and obstacles are visited nearest first, so that a beam already shorter than an
// obstacle's distance skips it. The chair is never a candidate. scan_world() is the plain
// b2World::RayCast version (a callback that skips the chair by category bits and clips to each
// hit); both give the same ranges.
class LidarScanner {
 public:
  explicit LidarScanner(const LidarSpec& spec, const LidarFaults& faults = {});
  double beam_angle(int i) const;
  // Noise-free ranges (m), clipped to [range_min, range_max], into out[0..beams). Glass
  // obstacles are skipped; with faults.incidence_max > 0, a beam whose nearest hit meets the
  // surface farther than that from its normal reads range_max (no return). scan_world() knows
  // neither (the reference is the opaque world). `people` are discs (bodies or legs, not in the
  // b2World) both add by the exact ray-circle intersection; a disc that holds the sensor blocks
  // the beams of its half-plane (range_min).
  void scan(const b2Transform& chair, const std::vector<ObstaclePoly>& obstacles,
            const std::vector<Circle>& people, float* out);
  void scan_world(const b2World& world, const b2Transform& chair, uint16 chair_category,
                  const std::vector<Circle>& people, float* out) const;
  // Adds N(0, sigma^2) to every beam that hit something (then re-clips); draws are made for every
  // beam so that the random stream does not depend on the scene.
  void add_noise(Rng& rng, float* out) const;
  // The per-beam faults of LidarFaults, in this order: dropout, bursts (both read range_max),
  // dust (range_min). Draws from `rng` (not the simulator's, whose stream stays that of a run
  // without faults) a fixed number of times per scan for each fault that is on.
  void add_faults(Rng& rng, float* out) const;

 private:
  b2Vec2 origin(const b2Transform& chair) const;
  // Clips out[lo..hi] to the discs; with `cos_hit`, each clipped beam's incidence cosine.
  void scan_circles(const b2Transform& chair, const std::vector<Circle>& people, bool spans,
                    float* out, float* cos_hit) const;
  LidarSpec spec_;
  LidarFaults faults_;
  double step_;                        // rad between beams
  std::vector<float> cos_, sin_;       // chair-frame beam directions
  std::vector<int> order_, lo_, hi_;   // per-scan scratch: visiting order, beam span
  std::vector<float> dist_;            // per-scan scratch: sensor-to-obstacle distance
  std::vector<float> cos_hit_;         // per-scan scratch: cos of each beam's incidence
};

}  // namespace cdds::sim::detail
