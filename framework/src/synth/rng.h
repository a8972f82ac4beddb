// Seeded random draws for the synthetic data: std::mt19937_64 is specified bit-exactly by the standard, but the
// std::*_distribution classes are not, so uniform and normal draws are made here to stay identical everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace c3reg::synth {

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}

  // [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Standard normal by Box-Muller (one value per call, so the draw count per call is fixed).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace c3reg::synth
