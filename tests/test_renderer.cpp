// Embree renderer on analytic scenes whose depth, normal and shading have closed forms: the camera inside a
// tessellated sphere, and a plane seen straight on and through a model transform.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include "c3reg/error.h"
#include "embree_renderer.h"
#include "render_scenes.h"

using c3reg::EmbreeBuildQuality;
using c3reg::EmbreeRenderer;
using c3reg::Mesh;
using c3reg::RayTable;
using c3reg::RenderResult;
using namespace c3reg::test_scenes;

namespace {

const int kPacketWidths[] = {4, 8, 16};

}  // namespace

TEST_CASE("embree renderer: camera at the centre of a tessellated sphere", "[renderer][embree]") {
  const double R_mm = 50.0;
  const Mesh sphere = uv_sphere(R_mm, 100, 100);
  REQUIRE(sphere.triangle_count() == 19800);

  // Tessellation error: a flat triangle whose vertices lie on the sphere lies in a plane at distance h_f from the
  // centre, so any point of it is between h_f and R from the centre, and its normal makes an angle with the ray
  // from the centre whose cosine is h_f/|p| >= h_f/R. The bounds below use the smallest h_f of the mesh.
  double h_min_mm = R_mm;
  for (const auto& face : sphere.faces) {
    const Eigen::Vector3d a = sphere.vertices_mm[face[0]].cast<double>(), b = sphere.vertices_mm[face[1]].cast<double>(),
                          c = sphere.vertices_mm[face[2]].cast<double>();
    h_min_mm = std::min(h_min_mm, std::abs((b - a).cross(c - a).normalized().dot(a)));
  }
  REQUIRE(h_min_mm / R_mm > 0.999);  // the mesh is fine enough for the bounds to mean something
  const double cos_min = h_min_mm / R_mm;
  const double float_slack_mm = 1e-4 * R_mm;

  const RayTable rays = pinhole_rays(96, 72, 40.0);  // about 100° across
  const Eigen::Isometry3d T_model_camera = pose(30, -20, 75, Eigen::Vector3d::Zero());
  for (int width : kPacketWidths) {
    EmbreeRenderer renderer(EmbreeBuildQuality::High, true, width);
    renderer.set_mesh(sphere);
    RenderResult result;
    renderer.render(rays, T_model_camera, c3reg::kRenderAll, &result);
    int checked = 0;
    for (int v = 0; v < rays.height_px; ++v) {
      for (int u = 0; u < rays.width_px; ++u) {
        const Eigen::Vector3f ray = rays.ray_camera[rays.index(u, v)];
        const double depth_mm = result.depth_mm.at<float>(v, u);
        INFO("packet width " << width << " pixel (" << u << ", " << v << ") depth " << depth_mm);
        REQUIRE(depth_mm >= h_min_mm * ray.z() - float_slack_mm);
        REQUIRE(depth_mm <= R_mm * ray.z() + float_slack_mm);
        REQUIRE(-at3(result.normals_camera, u, v).dot(ray) >= cos_min - 1e-5);
        REQUIRE(result.shading.at<float>(v, u) >= 0.1 + 0.9 * cos_min - 1e-5);
        REQUIRE(result.shading.at<float>(v, u) <= 1.0f);
        // The hit point lies on the sphere (within the tessellation) and on the plane of the reported triangle.
        const Eigen::Vector3d p = at3(result.hit_point_model, u, v).cast<double>();
        REQUIRE(p.norm() >= h_min_mm - float_slack_mm);
        REQUIRE(p.norm() <= R_mm + float_slack_mm);
        const int id = result.primitive_id.at<int32_t>(v, u);
        REQUIRE(id >= 0);
        REQUIRE(id < static_cast<int>(sphere.triangle_count()));
        const auto& face = sphere.faces[id];
        const Eigen::Vector3d a = sphere.vertices_mm[face[0]].cast<double>(),
                              b = sphere.vertices_mm[face[1]].cast<double>(),
                              c = sphere.vertices_mm[face[2]].cast<double>();
        REQUIRE(std::abs((b - a).cross(c - a).normalized().dot(p - a)) < float_slack_mm);
        ++checked;
      }
    }
    REQUIRE(checked == rays.width_px * rays.height_px);
  }
}

TEST_CASE("embree renderer: plane z = d straight ahead", "[renderer][embree]") {
  const double d_mm = 100.0;
  const RayTable rays = pinhole_rays(64, 48, 50.0);
  for (bool flipped : {false, true}) {
    const Mesh plane = plane_z(d_mm, 1000.0, flipped);
    for (int width : kPacketWidths) {
      EmbreeRenderer renderer(EmbreeBuildQuality::High, true, width);
      renderer.set_mesh(plane);
      RenderResult result;
      renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderAll, &result);
      std::set<int> ids;
      for (int v = 0; v < rays.height_px; ++v) {
        for (int u = 0; u < rays.width_px; ++u) {
          INFO("flipped " << flipped << " packet width " << width << " pixel (" << u << ", " << v << ")");
          const Eigen::Vector3f ray = rays.ray_camera[rays.index(u, v)];
          REQUIRE(result.depth_mm.at<float>(v, u) == Approx(d_mm).margin(1e-4));
          REQUIRE((at3(result.normals_camera, u, v) - Eigen::Vector3f(0, 0, -1)).norm() < 1e-6);
          REQUIRE(result.shading.at<float>(v, u) == Approx(0.1 + 0.9 * ray.z()).margin(1e-6));
          const Eigen::Vector3f p = at3(result.hit_point_model, u, v);
          REQUIRE(p.z() == Approx(d_mm).margin(1e-4));
          REQUIRE(p.x() == Approx(d_mm * ray.x() / ray.z()).margin(1e-4));
          ids.insert(result.primitive_id.at<int32_t>(v, u));
        }
      }
      REQUIRE(ids == std::set<int>{0, 1});  // the diagonal of the square crosses the image
    }
  }
}

TEST_CASE("embree renderer: plane seen through a model transform", "[renderer][embree]") {
  // The model's plane z_model = d seen by a camera at pose T_model_camera = (R, t): in the camera frame its
  // normal is n = Rᵀ e_z and its points satisfy n·x = d − t_z, so the ray r meets it at s = (d − t_z)/(n·r) and
  // the z-depth is s·r_z.
  const double d_mm = 100.0;
  const Mesh plane = plane_z(d_mm, 5000.0, false);
  const RayTable rays = pinhole_rays(64, 48, 60.0);
  EmbreeRenderer renderer;
  renderer.set_mesh(plane);
  const Eigen::Isometry3d T_model_camera = pose(20, -10, 35, Eigen::Vector3d(5, -3, 10));
  const Eigen::Vector3d n_camera = T_model_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  RenderResult result;
  renderer.render(rays, T_model_camera, c3reg::kRenderAll, &result);
  for (int v = 0; v < rays.height_px; ++v) {
    for (int u = 0; u < rays.width_px; ++u) {
      INFO("pixel (" << u << ", " << v << ")");
      const Eigen::Vector3d ray = rays.ray_camera[rays.index(u, v)].cast<double>();
      const double s_mm = (d_mm - T_model_camera.translation().z()) / n_camera.dot(ray);
      REQUIRE(s_mm > 0);
      REQUIRE(result.depth_mm.at<float>(v, u) == Approx(s_mm * ray.z()).epsilon(1e-5));
      REQUIRE((at3(result.normals_camera, u, v).cast<double>() + n_camera).norm() < 1e-5);
      REQUIRE(result.shading.at<float>(v, u) == Approx(0.1 + 0.9 * n_camera.dot(ray)).margin(1e-5));
      REQUIRE(at3(result.hit_point_model, u, v).z() == Approx(d_mm).margin(1e-3));
    }
  }
}

TEST_CASE("embree renderer: inactive and missing rays, buffer reuse", "[renderer][embree]") {
  const double d_mm = 100.0;
  const Mesh plane = plane_z(d_mm, 20.0, false);  // covers only the middle of the image
  RayTable rays = pinhole_rays(40, 30, 50.0);
  for (std::size_t i = 0; i < rays.active.size(); i += 3) rays.active[i] = 0;
  for (int width : kPacketWidths) {
    EmbreeRenderer renderer(EmbreeBuildQuality::Medium, false, width);
    renderer.set_mesh(plane);
    RenderResult result;
    result.depth_mm = cv::Mat(rays.height_px, rays.width_px, CV_32F, cv::Scalar(7.f));  // stale values
    result.primitive_id = cv::Mat(rays.height_px, rays.width_px, CV_32S, cv::Scalar(7));
    const void* depth_buffer = result.depth_mm.data;
    renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderAll, &result);
    REQUIRE(result.depth_mm.data == depth_buffer);  // the caller's buffer is reused, not reallocated
    int hits = 0, misses = 0;
    for (int v = 0; v < rays.height_px; ++v) {
      for (int u = 0; u < rays.width_px; ++u) {
        INFO("packet width " << width << " pixel (" << u << ", " << v << ")");
        const std::size_t i = rays.index(u, v);
        const Eigen::Vector3f ray = rays.ray_camera[i];
        const bool inside = std::abs(d_mm * ray.x() / ray.z()) < 20.0 && std::abs(d_mm * ray.y() / ray.z()) < 20.0;
        if (rays.active[i] && inside) {
          ++hits;
          REQUIRE(result.depth_mm.at<float>(v, u) == Approx(d_mm).margin(1e-4));
          REQUIRE(result.primitive_id.at<int32_t>(v, u) >= 0);
        } else {
          ++misses;
          REQUIRE(result.depth_mm.at<float>(v, u) == 0.f);
          REQUIRE(result.primitive_id.at<int32_t>(v, u) == -1);
          REQUIRE(at3(result.normals_camera, u, v).isZero());
          REQUIRE(result.shading.at<float>(v, u) == 0.f);
        }
      }
    }
    REQUIRE(hits > 100);
    REQUIRE(misses > 100);
  }
}

TEST_CASE("embree renderer: moving the camera needs no rebuild", "[renderer][embree]") {
  const double d_mm = 100.0;
  const Mesh plane = plane_z(d_mm, 5000.0, false);
  const RayTable rays = pinhole_rays(32, 24, 30.0);
  const std::size_t centre = rays.index(16, 12);
  EmbreeRenderer renderer;
  renderer.set_mesh(plane);
  RenderResult result;
  for (double tz_mm : {0.0, 25.0, -40.0, 90.0}) {
    for (double tilt_deg : {0.0, 30.0}) {
      // Tilting about the camera's x axis: the plane's camera-frame normal is (0, sin, cos) of the tilt.
      const Eigen::Isometry3d T_model_camera = pose(tilt_deg, 0, 0, Eigen::Vector3d(3, -2, tz_mm));
      renderer.render(rays, T_model_camera, c3reg::kRenderDepth, &result);
      REQUIRE(result.primitive_id.empty());  // only the asked-for buffer is filled
      REQUIRE(result.normals_camera.empty());
      const double tilt = tilt_deg * kPi / 180;
      for (std::size_t i : {centre, std::size_t{0}, rays.ray_camera.size() - 1}) {
        const Eigen::Vector3d ray = rays.ray_camera[i].cast<double>();
        const double s_mm = (d_mm - tz_mm) / (std::sin(tilt) * ray.y() + std::cos(tilt) * ray.z());
        INFO("tz " << tz_mm << " tilt " << tilt_deg << " pixel " << i);
        REQUIRE(result.depth_mm.at<float>(static_cast<int>(i / rays.width_px), static_cast<int>(i % rays.width_px)) ==
                Approx(s_mm * ray.z()).epsilon(1e-5));
      }
    }
  }
}

TEST_CASE("embree renderer: rays aimed at shared edges of a closed mesh never slip through", "[renderer][embree]") {
  // Every ray from inside a closed sphere must hit it; a ray through a shared edge is where a non-watertight
  // triangle test misses (about 8% of these rays without RTC_SCENE_FLAG_ROBUST), leaving a hole that the edge
  // loss would see as a depth discontinuity.
  const Mesh sphere = uv_sphere(50.0, 60, 120);
  const Eigen::Vector3d origin_mm(3, -2, 5);
  RayTable rays;
  rays.width_px = 128;
  rays.height_px = 128;
  for (int i = 0; i < rays.width_px * rays.height_px; ++i) {
    const auto& face = sphere.faces[(static_cast<std::size_t>(i) * 7919) % sphere.faces.size()];
    const int edge = i % 3;
    const double s = std::fmod(i * 0.6180339887, 1.0);
    const Eigen::Vector3d on_edge = (1 - s) * sphere.vertices_mm[face[edge]].cast<double>() +
                                    s * sphere.vertices_mm[face[(edge + 1) % 3]].cast<double>();
    rays.ray_camera.push_back((on_edge - origin_mm).normalized().cast<float>());
    rays.active.push_back(1);
  }
  Eigen::Isometry3d T_model_camera = Eigen::Isometry3d::Identity();
  T_model_camera.translation() = origin_mm;
  EmbreeRenderer renderer;  // the defaults are what the registration uses
  renderer.set_mesh(sphere);
  RenderResult result;
  renderer.render(rays, T_model_camera, c3reg::kRenderPrimitive, &result);
  REQUIRE(cv::countNonZero(result.primitive_id < 0) == 0);
  REQUIRE(renderer.packet_width() >= 4);  // auto resolved to a real width
}

TEST_CASE("embree renderer: broken meshes and calls are refused", "[renderer][embree]") {
  REQUIRE_THROWS_WITH(EmbreeRenderer(EmbreeBuildQuality::High, true, 5), Catch::Contains("packet width 5"));
  EmbreeRenderer renderer;
  RenderResult result;
  const RayTable rays = pinhole_rays(4, 4, 4.0);
  REQUIRE_THROWS_WITH(renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth, &result),
                      Catch::Contains("before set_mesh"));
  REQUIRE_THROWS_WITH(renderer.set_mesh(Mesh{}), Catch::Contains("empty"));
  Mesh bad = plane_z(1.0, 1.0, false);
  bad.faces[1] = Eigen::Vector3i(0, 2, 4);
  REQUIRE_THROWS_WITH(renderer.set_mesh(bad), Catch::Contains("face 1") && Catch::Contains("index 4"));
  renderer.set_mesh(plane_z(1.0, 1.0, false));
  RayTable short_table = rays;
  short_table.active.pop_back();
  REQUIRE_THROWS_WITH(renderer.render(short_table, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth, &result),
                      Catch::Contains("active flags"));
}

TEST_CASE("embree renderer: speed at 1350x1080 on a 1e6-triangle sphere (printed, not asserted)",
          "[renderer][embree][speed]") {
  const Mesh sphere = uv_sphere(50.0, 500, 1000);
  const RayTable rays = pinhole_rays(1350, 1080, 400.0);
  EmbreeRenderer renderer;
  const auto build_start = std::chrono::steady_clock::now();
  renderer.set_mesh(sphere);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
  RenderResult result;
  const int renders = 3;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < renders; ++k) {
    renderer.render(rays, pose(0, 0, 10.0 * k, Eigen::Vector3d(1, 2, 3)), c3reg::kRenderDepth, &result);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("embree: %zu triangles, BVH build %.2f s, depth-only %.1f Mrays/s (%.1f ms per 1350x1080 frame)\n",
              sphere.triangle_count(), build_s, renders * rays.ray_camera.size() / seconds / 1e6,
              1e3 * seconds / renders);
  REQUIRE(result.depth_mm.at<float>(540, 675) > 0.f);
}
