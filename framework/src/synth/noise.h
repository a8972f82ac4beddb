// Seeded lattice noise in 3-D (value and gradient noise, fractal sums) for the phantom's surface relief and the
// procedural mucosa texture. Pure integer hashing, so results are the same on every platform.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>

namespace c3reg::synth {

// Smooth noise with unit lattice spacing, roughly in [-1, 1].
double value_noise(const Eigen::Vector3d& p, uint64_t seed);
// Perlin-style gradient noise: 0 at lattice points, roughly in [-1, 1], no energy at the lattice frequency's DC.
double gradient_noise(const Eigen::Vector3d& p, uint64_t seed);
// Fractal sum of gradient noise: octave k has frequency 2^k and weight 2^-k; normalised to roughly [-1, 1].
double fbm(const Eigen::Vector3d& p, int octaves, uint64_t seed);
// Ridged fractal noise in [0, 1]: close to 1 along thin, branching zero-crossing lines of the gradient noise
// (vessel-like), small elsewhere.
double ridged(const Eigen::Vector3d& p, int octaves, uint64_t seed);

// 0 below e0, 1 above e1, a C1 ramp between: for soft band edges and thresholds.
inline double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

}  // namespace c3reg::synth
