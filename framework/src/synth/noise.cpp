// Lattice noise for the synthetic phantom and texture (see noise.h).
#include "noise.h"

#include <algorithm>
#include <cmath>

namespace c3reg::synth {
namespace {

uint64_t mix64(uint64_t x) {  // splitmix64 finaliser: every input bit affects every output bit
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

// One finaliser over a linear mix of the coordinates: the odd multipliers keep neighbouring cells apart, and the
// finaliser decorrelates them (four chained finalisers cost 4x and look no different).
uint64_t lattice_hash(int64_t ix, int64_t iy, int64_t iz, uint64_t seed) {
  return mix64(seed * 0xD6E8FEB86659FD93ull + static_cast<uint64_t>(ix) * 0x9E3779B97F4A7C15ull +
               static_cast<uint64_t>(iy) * 0xC2B2AE3D27D4EB4Full + static_cast<uint64_t>(iz) * 0x165667B19E3779F9ull);
}

double to_signed_unit(uint64_t h) { return static_cast<double>(h >> 11) * (2.0 / 9007199254740992.0) - 1.0; }

double fade(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }  // C2 at lattice points

// The 12 cube-edge directions give gradient noise without the axis-aligned bias of random unit vectors' clumps.
double corner_gradient_dot(uint64_t h, double dx, double dy, double dz) {
  switch (h % 12) {
    case 0: return dx + dy;
    case 1: return -dx + dy;
    case 2: return dx - dy;
    case 3: return -dx - dy;
    case 4: return dx + dz;
    case 5: return -dx + dz;
    case 6: return dx - dz;
    case 7: return -dx - dz;
    case 8: return dy + dz;
    case 9: return -dy + dz;
    case 10: return dy - dz;
    default: return -dy - dz;
  }
}

template <class CornerValue>
double trilinear_lattice(const Eigen::Vector3d& p, CornerValue corner) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const auto ix = static_cast<int64_t>(fx), iy = static_cast<int64_t>(fy), iz = static_cast<int64_t>(fz);
  const double dx = p.x() - fx, dy = p.y() - fy, dz = p.z() - fz;
  const double u = fade(dx), v = fade(dy), w = fade(dz);
  double c[2][2][2];
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (int e = 0; e < 2; ++e) c[a][b][e] = corner(ix + a, iy + b, iz + e, dx - a, dy - b, dz - e);
  auto lerp = [](double s, double t, double k) { return s + k * (t - s); };
  const double x00 = lerp(c[0][0][0], c[1][0][0], u), x10 = lerp(c[0][1][0], c[1][1][0], u);
  const double x01 = lerp(c[0][0][1], c[1][0][1], u), x11 = lerp(c[0][1][1], c[1][1][1], u);
  return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

}  // namespace

double value_noise(const Eigen::Vector3d& p, uint64_t seed) {
  return trilinear_lattice(p, [seed](int64_t x, int64_t y, int64_t z, double, double, double) {
    return to_signed_unit(lattice_hash(x, y, z, seed));
  });
}

double gradient_noise(const Eigen::Vector3d& p, uint64_t seed) {
  return trilinear_lattice(p, [seed](int64_t x, int64_t y, int64_t z, double dx, double dy, double dz) {
    return corner_gradient_dot(lattice_hash(x, y, z, seed), dx, dy, dz);
  });
}

double fbm(const Eigen::Vector3d& p, int octaves, uint64_t seed) {
  double sum = 0, weight = 1, total_weight = 0, frequency = 1;
  for (int k = 0; k < octaves; ++k) {
    sum += weight * gradient_noise(p * frequency, seed + 0x1000193ull * static_cast<uint64_t>(k));
    total_weight += weight;
    weight *= 0.5;
    frequency *= 2.0;
  }
  return total_weight > 0 ? sum / total_weight : 0.0;
}

double ridged(const Eigen::Vector3d& p, int octaves, uint64_t seed) {
  double sum = 0, weight = 1, total_weight = 0, frequency = 1;
  for (int k = 0; k < octaves; ++k) {
    const double n = gradient_noise(p * frequency, seed + 0x1000193ull * static_cast<uint64_t>(k));
    const double ridge = 1.0 - std::min(1.0, std::abs(n));
    sum += weight * ridge * ridge;
    total_weight += weight;
    weight *= 0.5;
    frequency *= 2.0;
  }
  return total_weight > 0 ? sum / total_weight : 0.0;
}

}  // namespace c3reg::synth
