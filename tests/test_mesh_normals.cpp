// Smooth normals: per vertex (area-weighted) and interpolated across a face, on scenes with closed-form normals.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>

#include "c3reg/mesh_normals.h"

namespace {

// A UV sphere of radius r about the origin, faces wound outwards.
c3reg::Mesh sphere(float r, int rings, int segments) {
  c3reg::Mesh m;
  const double pi = 3.14159265358979323846;
  m.vertices_mm.emplace_back(0, 0, r);
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double theta = pi * i / rings, phi = 2 * pi * j / segments;
      m.vertices_mm.emplace_back(r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi),
                                 r * std::cos(theta));
    }
  m.vertices_mm.emplace_back(0, 0, -r);
  const int south = static_cast<int>(m.vertices_mm.size()) - 1;
  auto at = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) m.faces.emplace_back(0, at(1, j), at(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      m.faces.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
      m.faces.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
    }
  for (int j = 0; j < segments; ++j) m.faces.emplace_back(south, at(rings - 1, j + 1), at(rings - 1, j));
  return m;
}

double angle_deg(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f)) * 180 / 3.14159265358979;
}

}  // namespace

TEST_CASE("vertex normals: radial on a sphere, and smoother than the faces' inside each face", "[mesh_normals]") {
  const c3reg::Mesh m = sphere(10, 24, 48);
  const auto n = c3reg::vertex_normals(m);
  REQUIRE(n.size() == m.vertices_mm.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    CHECK(std::abs(n[i].norm() - 1) < 1e-5);
    // Outward, as the faces wind, and radial up to the tilt of the quads' diagonal split (one face's angular size,
    // 7.5 degrees here, sets its scale).
    CHECK(angle_deg(n[i], m.vertices_mm[i]) < 2.0);
  }
  // Inside a face, the interpolated normal follows the sphere's (the radial direction) much closer than the face's
  // own normal, which is off by up to half a face's angular size.
  double sum_smooth = 0, sum_flat = 0;
  int count = 0;
  for (int f = 0; f < static_cast<int>(m.faces.size()); f += 7) {
    const auto& face = m.faces[f];
    const Eigen::Vector3f a = m.vertices_mm[face[0]], b = m.vertices_mm[face[1]], c = m.vertices_mm[face[2]];
    const Eigen::Vector3f p = 0.6f * a + 0.3f * b + 0.1f * c;
    sum_smooth += angle_deg(c3reg::interpolated_normal(m, n, f, p), p);
    sum_flat += angle_deg((b - a).cross(c - a), p);
    ++count;
  }
  INFO("mean error: interpolated " << sum_smooth / count << " deg, face normal " << sum_flat / count << " deg");
  CHECK(sum_smooth < 0.5 * sum_flat);
}

TEST_CASE("vertex normals: weighted by area, and interpolated exactly at the vertices and on a plane", "[mesh_normals]") {
  // Two faces meet at the edge v0-v1: a big one in the plane z = 0 (normal +z, area 50) and a small one in the plane
  // x = 0 (normal +x, area 0.5). The shared vertices' normal is (0.5, 0, 50) normalized.
  c3reg::Mesh m;
  m.vertices_mm = {{0, 0, 0}, {0, 10, 0}, {10, 0, 0}, {0, 0, 0.1f}};
  m.faces = {{0, 2, 1}, {0, 1, 3}};
  m.faces[0] = {0, 2, 1};  // (2-0) x (1-0) = (10,0,0) x (0,10,0) = +z, length 100
  m.faces[1] = {0, 1, 3};  // (1-0) x (3-0) = (0,10,0) x (0,0,0.1) = +x, length 1
  const auto n = c3reg::vertex_normals(m);
  const Eigen::Vector3f expected = Eigen::Vector3f(1, 0, 100).normalized();
  CHECK((n[0] - expected).norm() < 1e-6);
  CHECK((n[1] - expected).norm() < 1e-6);
  CHECK((n[2] - Eigen::Vector3f(0, 0, 1)).norm() < 1e-6);
  CHECK((n[3] - Eigen::Vector3f(1, 0, 0)).norm() < 1e-6);
  // At a vertex the interpolation gives that vertex's normal, between them the normalized blend.
  CHECK((c3reg::interpolated_normal(m, n, 0, m.vertices_mm[2]) - n[2]).norm() < 1e-6);
  const Eigen::Vector3f mid = 0.5f * (m.vertices_mm[0] + m.vertices_mm[2]);
  CHECK((c3reg::interpolated_normal(m, n, 0, mid) - (n[0] + n[2]).normalized()).norm() < 1e-6);
  // A flat mesh keeps its plane's normal everywhere.
  c3reg::Mesh square;
  square.vertices_mm = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  square.faces = {{0, 1, 2}, {0, 2, 3}};
  const auto sn = c3reg::vertex_normals(square);
  for (float u : {0.1f, 0.5f, 0.9f})
    CHECK((c3reg::interpolated_normal(square, sn, 0, Eigen::Vector3f(u, 0.05f, 0)) - Eigen::Vector3f(0, 0, 1)).norm() < 1e-6);
  // A vertex of no face has no normal.
  square.vertices_mm.emplace_back(5, 5, 5);
  CHECK(c3reg::vertex_normals(square).back().isZero());
}
