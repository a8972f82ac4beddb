// Analytic scenes for the ground-truth tests: subdivided planar quads (walls, folds, boxes) the tests make their ray tables with make_ray_table.
#pragma once

#include <Eigen/Geometry>

#include "c3reg/mesh.h"

namespace c3reg_test {

// Adds the quad corner + [0, 1]·edge_u + [0, 1]·edge_v as nu x nv cells of two triangles each, wound so the
// triangles' normal is edge_u x edge_v. Returns the index of its first face.
inline int add_quad(c3reg::Mesh* mesh, const Eigen::Vector3f& corner, const Eigen::Vector3f& edge_u,
                    const Eigen::Vector3f& edge_v, int nu, int nv) {
  const int base = static_cast<int>(mesh->vertices_mm.size());
  const int first_face = static_cast<int>(mesh->faces.size());
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
      mesh->vertices_mm.push_back(corner + edge_u * (static_cast<float>(i) / nu) + edge_v * (static_cast<float>(j) / nv));
  auto at = [&](int i, int j) { return base + j * (nu + 1) + i; };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      mesh->faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      mesh->faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  return first_face;
}

// A quad facing the camera at the origin (normal -z), centred on (cx, cy) at depth z: half sizes hx, hy.
inline int add_facing_quad(c3reg::Mesh* mesh, float cx, float cy, float z, float hx, float hy, int n) {
  // edge_v x edge_u order gives normal -z: (0, 2hy, 0) x (2hx, 0, 0) = (0, 0, -4 hx hy).
  return add_quad(mesh, {cx - hx, cy - hy, z}, {0, 2 * hy, 0}, {2 * hx, 0, 0}, n, n);
}

}  // namespace c3reg_test
