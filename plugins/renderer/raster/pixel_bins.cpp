// bin_rays: each active ray goes to the cube face of its largest component, then to a grid cell on that face.
#include "pixel_bins.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "c3reg/error.h"

namespace c3reg {
namespace {

constexpr float kFieldPad = 1e-5f;  // face coordinates (tan of the angle off the face's axis)

// Face f = 2·axis + (sign < 0): +x, -x, +y, -y, +z, -z. Ties go to the lower face index, so every ray has one face.
int face_of(const Eigen::Vector3f& d) {
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (std::abs(d[a]) > std::abs(d[axis])) axis = a;
  return 2 * axis + (d[axis] < 0 ? 1 : 0);
}

CubeFace empty_face(int f) {
  CubeFace face;
  face.axis = f / 2;
  face.sign = f % 2 ? -1.f : 1.f;
  face.u_axis = (face.axis + 1) % 3;
  face.v_axis = (face.axis + 2) % 3;
  return face;
}

// Plane through the camera centre holding the rays with coordinate `c` (p or q, along `along`) equal to `at`,
// its normal pointing to coordinates above `at` (or below, when `above` is false).
Eigen::Vector3f bound_plane(const CubeFace& face, int along, float at, bool above) {
  Eigen::Vector3f n = Eigen::Vector3f::Zero();
  n[along] = 1.f;               // d[along] - at · sign·d[axis] >= 0  <=>  coordinate >= at (where sign·d[axis] > 0)
  n[face.axis] = -at * face.sign;
  if (!above) n = -n;
  return n.normalized();
}

}  // namespace

PixelBins bin_rays(const RayTable& rays, double rays_per_cell) {
  const std::size_t pixel_count = static_cast<std::size_t>(rays.width_px) * rays.height_px;
  check_ray_table(rays, "raster");
  if (!(rays_per_cell > 0)) fail("raster: rays per cell " + std::to_string(rays_per_cell) + " must be > 0");
  PixelBins bins;
  bins.width_px = rays.width_px;
  bins.height_px = rays.height_px;

  std::array<std::vector<uint32_t>, 6> members;
  for (std::size_t i = 0; i < pixel_count; ++i) {
    if (!rays.active[i]) continue;
    const Eigen::Vector3f& d = rays.ray_camera[i];
    if (!d.allFinite() || d.squaredNorm() == 0.f) continue;  // no ray: the table marks these inactive anyway
    members[face_of(d)].push_back(static_cast<uint32_t>(i));
  }

  for (int f = 0; f < 6; ++f) {
    CubeFace& face = bins.faces[f];
    face = empty_face(f);
    const std::vector<uint32_t>& on_face = members[f];
    if (on_face.empty()) continue;
    std::vector<float> p(on_face.size()), q(on_face.size());
    float p_min = std::numeric_limits<float>::infinity(), q_min = p_min, p_max = -p_min, q_max = -p_min;
    for (std::size_t k = 0; k < on_face.size(); ++k) {
      const Eigen::Vector3f& d = rays.ray_camera[on_face[k]];
      const float a = face.axis_coordinate(d);
      p[k] = d[face.u_axis] / a;
      q[k] = d[face.v_axis] / a;
      p_min = std::min(p_min, p[k]);
      p_max = std::max(p_max, p[k]);
      q_min = std::min(q_min, q[k]);
      q_max = std::max(q_max, q[k]);
    }
    // Square cells, about rays_per_cell rays each over the bounding box; a single ray gets one cell.
    const double width = std::max(1e-6f, p_max - p_min), height = std::max(1e-6f, q_max - q_min);
    const double cell = std::sqrt(width * height * rays_per_cell / static_cast<double>(on_face.size()));
    face.cells_p = std::max(1, static_cast<int>(std::ceil(width / cell)));
    face.cells_q = std::max(1, static_cast<int>(std::ceil(height / cell)));
    face.inv_cell = static_cast<float>(1.0 / cell);
    face.p0 = p_min;
    face.q0 = q_min;
    face.p1 = p_max;
    face.q1 = q_max;
    // The planes stand kFieldPad outside the outermost rays. With one ray on a face, or one row or column of them,
    // two opposite planes would otherwise be one plane with opposite normals, and a triangle clipped to both would
    // keep only what rounding left of it, so that triangles covering the ray were lost.
    face.bound_planes = {bound_plane(face, face.u_axis, p_min - kFieldPad, true),
                         bound_plane(face, face.u_axis, p_max + kFieldPad, false),
                         bound_plane(face, face.v_axis, q_min - kFieldPad, true),
                         bound_plane(face, face.v_axis, q_max + kFieldPad, false)};

    auto cell_of = [&](std::size_t k) {
      const int cp = std::min(face.cells_p - 1, static_cast<int>((p[k] - face.p0) * face.inv_cell));
      const int cq = std::min(face.cells_q - 1, static_cast<int>((q[k] - face.q0) * face.inv_cell));
      return static_cast<std::size_t>(cq) * face.cells_p + cp;
    };
    const std::size_t cell_count = static_cast<std::size_t>(face.cells_p) * face.cells_q;
    face.cell_start.assign(cell_count + 1, 0);
    for (std::size_t k = 0; k < on_face.size(); ++k) face.cell_start[cell_of(k) + 1] += 1;
    for (std::size_t c = 0; c < cell_count; ++c) face.cell_start[c + 1] += face.cell_start[c];
    const std::size_t w = static_cast<std::size_t>(face.cells_p) + 1;
    face.cell_sum.assign(w * (face.cells_q + 1), 0);
    for (int cq = 0; cq < face.cells_q; ++cq)
      for (int cp = 0; cp < face.cells_p; ++cp) {
        const std::size_t c = static_cast<std::size_t>(cq) * face.cells_p + cp;
        face.cell_sum[(cq + 1) * w + cp + 1] = (face.cell_start[c + 1] - face.cell_start[c]) +
                                               face.cell_sum[cq * w + cp + 1] + face.cell_sum[(cq + 1) * w + cp] -
                                               face.cell_sum[cq * w + cp];
      }
    std::vector<uint32_t> fill(face.cell_start.begin(), face.cell_start.end() - 1);
    face.pixel.resize(on_face.size());
    face.dx.resize(on_face.size());
    face.dy.resize(on_face.size());
    face.dz.resize(on_face.size());
    face.p.resize(on_face.size());
    face.q.resize(on_face.size());
    for (std::size_t k = 0; k < on_face.size(); ++k) {  // in table order within a cell: rows stay together
      const uint32_t slot = fill[cell_of(k)]++;
      const Eigen::Vector3f& d = rays.ray_camera[on_face[k]];
      face.pixel[slot] = on_face[k];
      face.p[slot] = p[k];
      face.q[slot] = q[k];
      face.dx[slot] = d.x();
      face.dy[slot] = d.y();
      face.dz[slot] = d.z();
    }
    bins.binned_rays += on_face.size();
  }
  for (int f = 1; f < 6; ++f) bins.first_slot[f] = bins.first_slot[f - 1] + bins.faces[f - 1].pixel.size();
  return bins;
}

}  // namespace c3reg
