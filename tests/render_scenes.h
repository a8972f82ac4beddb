// Scenes with closed-form images for the renderer tests: pinhole ray tables, a UV sphere, a square plane, poses.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>

#include "c3reg/mesh.h"
#include "c3reg/ray_table.h"

namespace c3reg::test_scenes {

using c3reg::Mesh;
using c3reg::RayTable;

constexpr double kPi = 3.14159265358979323846;

// Pinhole rays through pixel centres, principal point at the image centre, every ray active.
inline RayTable pinhole_rays(int width_px, int height_px, double focal_px) {
  RayTable rays;
  rays.width_px = width_px;
  rays.height_px = height_px;
  rays.ray_camera.resize(static_cast<std::size_t>(width_px) * height_px);
  rays.active.assign(rays.ray_camera.size(), 1);
  for (int v = 0; v < height_px; ++v) {
    for (int u = 0; u < width_px; ++u) {
      const Eigen::Vector3d ray((u + 0.5 - 0.5 * width_px) / focal_px, (v + 0.5 - 0.5 * height_px) / focal_px, 1.0);
      rays.ray_camera[rays.index(u, v)] = ray.normalized().cast<float>();
    }
  }
  return rays;
}

// UV sphere with its vertices on the sphere: 2·segments·(rings − 1) triangles.
inline Mesh uv_sphere(double radius_mm, int rings, int segments) {
  Mesh mesh;
  mesh.vertices_mm.emplace_back(0.f, 0.f, static_cast<float>(radius_mm));
  for (int r = 1; r < rings; ++r) {
    const double polar = kPi * r / rings;
    for (int s = 0; s < segments; ++s) {
      const double azimuth = 2 * kPi * s / segments;
      mesh.vertices_mm.push_back((radius_mm * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                                              std::sin(polar) * std::sin(azimuth), std::cos(polar)))
                                     .cast<float>());
    }
  }
  mesh.vertices_mm.emplace_back(0.f, 0.f, static_cast<float>(-radius_mm));
  const int south = static_cast<int>(mesh.vertices_mm.size()) - 1;
  auto ring_vertex = [&](int r, int s) { return 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    mesh.faces.emplace_back(0, ring_vertex(1, s), ring_vertex(1, s + 1));
    for (int r = 1; r + 1 < rings; ++r) {
      mesh.faces.emplace_back(ring_vertex(r, s), ring_vertex(r + 1, s), ring_vertex(r + 1, s + 1));
      mesh.faces.emplace_back(ring_vertex(r, s), ring_vertex(r + 1, s + 1), ring_vertex(r, s + 1));
    }
    mesh.faces.emplace_back(south, ring_vertex(rings - 1, s + 1), ring_vertex(rings - 1, s));
  }
  return mesh;
}

// Square of side 2·half_mm in the plane z = z_mm, two triangles; flipped reverses the winding.
inline Mesh plane_z(double z_mm, double half_mm, bool flipped) {
  Mesh mesh;
  const float z = static_cast<float>(z_mm), h = static_cast<float>(half_mm);
  mesh.vertices_mm = {{-h, -h, z}, {h, -h, z}, {h, h, z}, {-h, h, z}};
  mesh.faces = {{0, 1, 2}, {0, 2, 3}};
  if (flipped) {
    for (auto& face : mesh.faces) std::swap(face[1], face[2]);
  }
  return mesh;
}

inline Eigen::Vector3f at3(const cv::Mat& mat, int u, int v) {
  const cv::Vec3f& value = mat.at<cv::Vec3f>(v, u);
  return Eigen::Vector3f(value[0], value[1], value[2]);
}

inline Eigen::Isometry3d pose(double rx_deg, double ry_deg, double rz_deg, const Eigen::Vector3d& translation_mm) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(rz_deg * kPi / 180, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(ry_deg * kPi / 180, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rx_deg * kPi / 180, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = translation_mm;
  return T;
}

}  // namespace c3reg::test_scenes
