// A small, fully specified random generator (xoshiro256**), so that every random draw in cdds is
// reproducible across compilers and standard libraries, and its whole state fits in four integers
// that checkpoints can save. std::normal_distribution and friends are implementation-defined and
// hide state, which would break bit-identical resume.
#pragma once

#include <array>
#include <cstdint>

namespace cdds {

// Mixes a 64-bit value (splitmix64); used to seed generators and to derive independent seeds.
uint64_t splitmix64(uint64_t& state);

// An independent seed for stream `index` of a base seed (environment i of a run, episode k, ...).
uint64_t derive_seed(uint64_t base, uint64_t index);

class Rng {
 public:
  using State = std::array<uint64_t, 4>;

  explicit Rng(uint64_t seed = 0) { seed_with(seed); }
  void seed_with(uint64_t seed);

  uint64_t next_u64();
  // Uniform in [0, 1), 53 bits of mantissa.
  double uniform();
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0, without modulo bias.
  uint64_t below(uint64_t n);
  // Standard normal by the Box-Muller transform; uses two uniforms and keeps no cached value.
  double normal();
  // normal() in two steps, for drawing in order and transforming elsewhere (other threads):
  // normal() is box_muller(1 - uniform(), uniform()), the two uniforms drawn in that order.
  static double box_muller(double u1, double u2);
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

  const State& state() const { return s_; }
  void set_state(const State& s) { s_ = s; }

 private:
  State s_{};
};

}  // namespace cdds
