// Smooth surface normals of a triangle mesh: per vertex, and interpolated across a face, as a renderer's
// "smooth shading" uses them. A coarse CT mesh shaded with its face normals shows every facet as a flat patch with
// its own highlight, which no real colon does.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "c3reg/mesh.h"

namespace c3reg {

// Unit normal per vertex: the sum of the normals of the faces around it, each weighted by its area (the sum of
// unnormalized cross products does that), so a sliver next to a big face tilts it little. Follows the faces'
// winding; a vertex of no face, or only of degenerate ones, gets (0, 0, 0).
std::vector<Eigen::Vector3f> vertex_normals(const Mesh& mesh);

// The vertex normals of `face` interpolated at `point_mm` by its barycentric coordinates (the point is projected
// onto the face's plane), normalized. Falls back to the face normal where the interpolation vanishes.
Eigen::Vector3f interpolated_normal(const Mesh& mesh, const std::vector<Eigen::Vector3f>& normals, int face,
                                    const Eigen::Vector3f& point_mm);

}  // namespace c3reg
