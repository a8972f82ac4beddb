// The active rays of a ray table, sorted into a uniform grid on each face of a cube about the camera centre. A
// triangle seen from the camera projects onto a cube face (a gnomonic projection) as a straight-edged triangle, so
// the grid cells under its bounding box hold every ray that can hit it, and few that cannot. The raster renderer
// tests exactly those rays. Built once per ray table (a camera, mask and stage scale), never per render.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "c3reg/ray_table.h"

namespace c3reg {

// A face of the cube: the directions d whose largest component is sign·d[axis]. Face coordinates are
// p = d[u_axis] / (sign·d[axis]) and q = d[v_axis] / (sign·d[axis]), both in [-1, 1] on the face.
struct CubeFace {
  int axis = 2, u_axis = 0, v_axis = 1;
  float sign = 1.f;
  // The grid covers [p0, p0 + cells_p·cell) × [q0, q0 + cells_q·cell): the bounding box of this face's rays.
  float p0 = 0, q0 = 0, p1 = 0, q1 = 0, inv_cell = 1;
  int cells_p = 0, cells_q = 0;
  // The four planes through the camera centre that bound the grid's rays (n · d >= 0 inside), unit normals in the
  // camera frame: p >= p0, p <= p1, q >= q0, q <= q1.
  std::array<Eigen::Vector3f, 4> bound_planes;
  // Summed-area table of rays per cell, (cells_p + 1)·(cells_q + 1): how many rays a box of cells holds, in O(1).
  std::vector<uint32_t> cell_sum;
  std::vector<uint32_t> cell_start;  // cells_p·cells_q + 1 offsets into the per-ray arrays, cells row by row (q)
  // Per binned ray, in cell order: its pixel index in the table, its face coordinates and its unit camera-frame
  // direction.
  std::vector<uint32_t> pixel;
  std::vector<float> p, q;
  std::vector<float> dx, dy, dz;

  bool empty() const { return pixel.empty(); }
  // Rays in the cells [p_lo, p_hi] × [q_lo, q_hi] (inclusive, already within the grid).
  uint32_t rays_in(int p_lo, int p_hi, int q_lo, int q_hi) const {
    const std::size_t w = static_cast<std::size_t>(cells_p) + 1;
    return cell_sum[(q_hi + 1) * w + p_hi + 1] - cell_sum[q_lo * w + p_hi + 1] - cell_sum[(q_hi + 1) * w + p_lo] +
           cell_sum[q_lo * w + p_lo];
  }
  // The coordinate along the face's axis, > 0 in front of the face; a direction's (p, q) are d[u_axis] and d[v_axis]
  // over it.
  float axis_coordinate(const Eigen::Vector3f& d) const { return sign * d[axis]; }
};

struct PixelBins {
  int width_px = 0, height_px = 0;
  std::array<CubeFace, 6> faces;  // +x, -x, +y, -y, +z, -z; a face without rays is empty
  std::size_t binned_rays = 0;
  std::array<std::size_t, 6> first_slot{};  // where each face's rays start in arrays over all faces
};

// Bins every active ray of the table. Rays per grid cell is about rays_per_cell on average over a face's bounding
// box: fewer means less wasted testing at a triangle's border, more means less bookkeeping per triangle.
PixelBins bin_rays(const RayTable& rays, double rays_per_cell = 2.0);

}  // namespace c3reg
