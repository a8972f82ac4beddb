#include "c3reg/mesh_normals.h"

#include <Eigen/Geometry>

namespace c3reg {

std::vector<Eigen::Vector3f> vertex_normals(const Mesh& mesh) {
  std::vector<Eigen::Vector3d> sum(mesh.vertices_mm.size(), Eigen::Vector3d::Zero());
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices_mm[f[0]].cast<double>(), b = mesh.vertices_mm[f[1]].cast<double>(),
                          c = mesh.vertices_mm[f[2]].cast<double>();
    const Eigen::Vector3d area_normal = (b - a).cross(c - a);  // length = twice the area
    for (int k = 0; k < 3; ++k) sum[f[k]] += area_normal;
  }
  std::vector<Eigen::Vector3f> normals(sum.size(), Eigen::Vector3f::Zero());
  for (std::size_t i = 0; i < sum.size(); ++i) {
    const double n = sum[i].norm();
    if (n > 0) normals[i] = (sum[i] / n).cast<float>();
  }
  return normals;
}

Eigen::Vector3f interpolated_normal(const Mesh& mesh, const std::vector<Eigen::Vector3f>& normals, int face,
                                    const Eigen::Vector3f& point_mm) {
  const Eigen::Vector3i& f = mesh.faces[face];
  const Eigen::Vector3f a = mesh.vertices_mm[f[0]], b = mesh.vertices_mm[f[1]], c = mesh.vertices_mm[f[2]];
  const Eigen::Vector3f e0 = b - a, e1 = c - a, q = point_mm - a;
  const Eigen::Vector3f face_normal = e0.cross(e1);
  // Barycentric coordinates from the sub-triangle areas, signed along the face normal (Ericson, Real-Time Collision
  // Detection, 3.4): exact for a point on the face, the projection's coordinates for one slightly off it.
  const float twice_area_sq = face_normal.squaredNorm();
  if (twice_area_sq <= 0) return Eigen::Vector3f::Zero();
  const float w1 = face_normal.dot(q.cross(e1)) / twice_area_sq;  // weight of b
  const float w2 = face_normal.dot(e0.cross(q)) / twice_area_sq;  // weight of c
  const float w0 = 1.0f - w1 - w2;
  const Eigen::Vector3f n = w0 * normals[f[0]] + w1 * normals[f[1]] + w2 * normals[f[2]];
  const float length = n.norm();
  return length > 1e-6f ? Eigen::Vector3f(n / length) : Eigen::Vector3f(face_normal.normalized());
}

}  // namespace c3reg
