// The raster renderer on the scenes with closed-form images that the Embree renderer is held to, and against the
// Embree renderer itself on the CT colon through C3VD's omnidirectional camera: the raster renderer exists to draw
// the raycaster's image faster, so every pixel must agree.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <memory>
#include <set>
#include <string>

#include "c3reg/error.h"
#include "c3reg/synth/trajectory.h"
#include "embree_renderer.h"
#include "olympus_cf_hq190l.h"
#include "omni_camera.h"
#include "raster_renderer.h"
#include "render_scenes.h"

using c3reg::EmbreeRenderer;
using c3reg::Mesh;
using c3reg::RasterRenderer;
using c3reg::RayTable;
using c3reg::RenderResult;
using namespace c3reg::test_scenes;

namespace {

// Where the two renders disagree: a hit against a miss, or hits on different triangles more than 1 µm apart in
// depth (a ray through a shared edge may take either triangle). max_depth_difference_mm is over the other hits.
struct Agreement {
  int hits = 0, disagreeing = 0;
  double max_depth_difference_mm = 0;
};

Agreement compare(const RenderResult& a, const RenderResult& b) {
  Agreement agreement;
  for (int v = 0; v < a.depth_mm.rows; ++v)
    for (int u = 0; u < a.depth_mm.cols; ++u) {
      const int pa = a.primitive_id.at<int32_t>(v, u), pb = b.primitive_id.at<int32_t>(v, u);
      agreement.hits += pa >= 0;
      if ((pa >= 0) != (pb >= 0)) {
        ++agreement.disagreeing;
        continue;
      }
      if (pa < 0) continue;
      const double dz = std::abs(a.depth_mm.at<float>(v, u) - b.depth_mm.at<float>(v, u));
      if (pa != pb && dz > 1e-3) {
        ++agreement.disagreeing;
        continue;
      }
      agreement.max_depth_difference_mm = std::max(agreement.max_depth_difference_mm, dz);
    }
  return agreement;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::equal(a.datastart, a.dataend, b.datastart);  // bit for bit, NaN-free buffers
}

}  // namespace

TEST_CASE("raster renderer: camera at the centre of a tessellated sphere, one thread or two", "[renderer][raster]") {
  // The closed-form bounds of the Embree renderer's sphere test: depth between h_min·z and R·z, normal within the
  // tessellation's angle of the ray, the hit point on the plane of the triangle it names.
  const double R_mm = 50.0;
  const Mesh sphere = uv_sphere(R_mm, 100, 100);
  double h_min_mm = R_mm;
  for (const auto& face : sphere.faces) {
    const Eigen::Vector3d a = sphere.vertices_mm[face[0]].cast<double>(), b = sphere.vertices_mm[face[1]].cast<double>(),
                          c = sphere.vertices_mm[face[2]].cast<double>();
    h_min_mm = std::min(h_min_mm, std::abs((b - a).cross(c - a).normalized().dot(a)));
  }
  REQUIRE(h_min_mm / R_mm > 0.999);
  const double cos_min = h_min_mm / R_mm, float_slack_mm = 1e-4 * R_mm;
  const RayTable rays = pinhole_rays(96, 72, 40.0);
  const Eigen::Isometry3d T_model_camera = pose(30, -20, 75, Eigen::Vector3d::Zero());

  RenderResult one, two;
  RasterRenderer single(1), pair(2);
  single.set_mesh(sphere);
  pair.set_mesh(sphere);
  single.render(rays, T_model_camera, c3reg::kRenderAll, &one);
  pair.render(rays, T_model_camera, c3reg::kRenderAll, &two);
  for (int v = 0; v < rays.height_px; ++v)
    for (int u = 0; u < rays.width_px; ++u) {
      const Eigen::Vector3f ray = rays.ray_camera[rays.index(u, v)];
      const double depth_mm = one.depth_mm.at<float>(v, u);
      INFO("pixel (" << u << ", " << v << ") depth " << depth_mm);
      REQUIRE(depth_mm >= h_min_mm * ray.z() - float_slack_mm);
      REQUIRE(depth_mm <= R_mm * ray.z() + float_slack_mm);
      REQUIRE(-at3(one.normals_camera, u, v).dot(ray) >= cos_min - 1e-5);
      REQUIRE(one.shading.at<float>(v, u) >= 0.1 + 0.9 * cos_min - 1e-5);
      const Eigen::Vector3d p = at3(one.hit_point_model, u, v).cast<double>();
      REQUIRE(p.norm() >= h_min_mm - float_slack_mm);
      REQUIRE(p.norm() <= R_mm + float_slack_mm);
      const int id = one.primitive_id.at<int32_t>(v, u);
      REQUIRE(id >= 0);
      const auto& face = sphere.faces[id];
      const Eigen::Vector3d a = sphere.vertices_mm[face[0]].cast<double>(),
                            b = sphere.vertices_mm[face[1]].cast<double>(),
                            c = sphere.vertices_mm[face[2]].cast<double>();
      REQUIRE(std::abs((b - a).cross(c - a).normalized().dot(p - a)) < float_slack_mm);
    }
  // Two threads split the triangles and merge by the same nearest-then-lowest-index rule: the same image.
  CHECK(identical(one.depth_mm, two.depth_mm));
  CHECK(identical(one.primitive_id, two.primitive_id));
  CHECK(identical(one.normals_camera, two.normals_camera));
}

TEST_CASE("raster renderer: plane seen straight on and through a model transform, inactive rays",
          "[renderer][raster]") {
  const double d_mm = 100.0;
  RasterRenderer renderer(1);
  SECTION("straight ahead, either winding: depth d, normal -z, both triangles seen") {
    const RayTable rays = pinhole_rays(64, 48, 50.0);
    for (bool flipped : {false, true}) {
      const Mesh plane = plane_z(d_mm, 1000.0, flipped);
      renderer.set_mesh(plane);
      RenderResult result;
      renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderAll, &result);
      std::set<int> ids;
      for (int v = 0; v < rays.height_px; ++v)
        for (int u = 0; u < rays.width_px; ++u) {
          INFO("flipped " << flipped << " pixel (" << u << ", " << v << ")");
          const Eigen::Vector3f ray = rays.ray_camera[rays.index(u, v)];
          REQUIRE(result.depth_mm.at<float>(v, u) == Approx(d_mm).margin(1e-4));
          REQUIRE((at3(result.normals_camera, u, v) - Eigen::Vector3f(0, 0, -1)).norm() < 1e-6);
          REQUIRE(result.shading.at<float>(v, u) == Approx(0.1 + 0.9 * ray.z()).margin(1e-6));
          REQUIRE(at3(result.hit_point_model, u, v).x() == Approx(d_mm * ray.x() / ray.z()).margin(1e-4));
          ids.insert(result.primitive_id.at<int32_t>(v, u));
        }
      REQUIRE(ids == std::set<int>{0, 1});
    }
  }
  SECTION("through a model transform: z-depth s·r_z with s = (d - t_z) / (n·r)") {
    const Mesh plane = plane_z(d_mm, 5000.0, false);
    const RayTable rays = pinhole_rays(64, 48, 60.0);
    renderer.set_mesh(plane);
    const Eigen::Isometry3d T_model_camera = pose(20, -10, 35, Eigen::Vector3d(5, -3, 10));
    const Eigen::Vector3d n_camera = T_model_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
    RenderResult result;
    renderer.render(rays, T_model_camera, c3reg::kRenderAll, &result);
    for (int v = 0; v < rays.height_px; ++v)
      for (int u = 0; u < rays.width_px; ++u) {
        INFO("pixel (" << u << ", " << v << ")");
        const Eigen::Vector3d ray = rays.ray_camera[rays.index(u, v)].cast<double>();
        const double s_mm = (d_mm - T_model_camera.translation().z()) / n_camera.dot(ray);
        REQUIRE(result.depth_mm.at<float>(v, u) == Approx(s_mm * ray.z()).epsilon(1e-5));
        REQUIRE((at3(result.normals_camera, u, v).cast<double>() + n_camera).norm() < 1e-5);
        REQUIRE(at3(result.hit_point_model, u, v).z() == Approx(d_mm).margin(1e-3));
      }
  }
  SECTION("inactive rays and rays past the plane's edge are misses in every buffer") {
    const Mesh plane = plane_z(d_mm, 20.0, false);
    RayTable rays = pinhole_rays(40, 30, 50.0);
    for (std::size_t i = 0; i < rays.active.size(); i += 3) rays.active[i] = 0;
    renderer.set_mesh(plane);
    RenderResult result;
    result.depth_mm = cv::Mat(rays.height_px, rays.width_px, CV_32F, cv::Scalar(7.f));  // stale values
    renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderAll, &result);
    int hits = 0, misses = 0;
    for (int v = 0; v < rays.height_px; ++v)
      for (int u = 0; u < rays.width_px; ++u) {
        INFO("pixel (" << u << ", " << v << ")");
        const std::size_t i = rays.index(u, v);
        const Eigen::Vector3f ray = rays.ray_camera[i];
        const bool inside = std::abs(d_mm * ray.x() / ray.z()) < 20.0 && std::abs(d_mm * ray.y() / ray.z()) < 20.0;
        if (rays.active[i] && inside) {
          ++hits;
          REQUIRE(result.depth_mm.at<float>(v, u) == Approx(d_mm).margin(1e-4));
        } else {
          ++misses;
          REQUIRE(result.depth_mm.at<float>(v, u) == 0.f);
          REQUIRE(result.primitive_id.at<int32_t>(v, u) == -1);
          REQUIRE(at3(result.normals_camera, u, v).isZero());
          REQUIRE(result.shading.at<float>(v, u) == 0.f);
        }
      }
    REQUIRE(hits > 100);
    REQUIRE(misses > 100);
  }
}

TEST_CASE("raster renderer: rays aimed at shared edges and vertices of a closed mesh never slip through",
          "[renderer][raster]") {
  // Every ray from inside a closed sphere hits it. A ray through a shared edge or vertex is where an edge test that
  // is not computed alike for both triangles misses, leaving a hole the edge loss would see as a depth edge.
  const Mesh sphere = uv_sphere(50.0, 60, 120);
  const Eigen::Vector3d origin_mm(3, -2, 5);
  RayTable rays;
  rays.width_px = 128;
  rays.height_px = 128;
  for (int i = 0; i < rays.width_px * rays.height_px; ++i) {
    const auto& face = sphere.faces[(static_cast<std::size_t>(i) * 7919) % sphere.faces.size()];
    const int edge = i % 3;
    const double s = i % 16 == 0 ? 0.0 : std::fmod(i * 0.6180339887, 1.0);  // every 16th ray through a vertex
    const Eigen::Vector3d on_edge = (1 - s) * sphere.vertices_mm[face[edge]].cast<double>() +
                                    s * sphere.vertices_mm[face[(edge + 1) % 3]].cast<double>();
    rays.ray_camera.push_back((on_edge - origin_mm).normalized().cast<float>());
    rays.active.push_back(1);
  }
  Eigen::Isometry3d T_model_camera = Eigen::Isometry3d::Identity();
  T_model_camera.translation() = origin_mm;
  RasterRenderer renderer;
  renderer.set_mesh(sphere);
  RenderResult result;
  renderer.render(rays, T_model_camera, c3reg::kRenderPrimitive, &result);
  REQUIRE(cv::countNonZero(result.primitive_id < 0) == 0);
}

TEST_CASE("raster renderer: a small, distant triangle seen almost edge-on has no false hits", "[renderer][raster]") {
  // A 0.4 mm triangle 80 mm away whose plane passes 1e-4 mm from the camera centre. Its three edge planes through
  // the centre nearly coincide: built from v_a x v_b of the long corner vectors, their signs were rounding, and
  // rays far off the triangle passed all three tests at a depth of a few mm (seen on a procedural phantom as
  // bogus near hits in front of the far wall).
  const Eigen::Vector3d a(7.48, -37.44, 73.11), b = a + Eigen::Vector3d(0.02, -0.17, 0.32);
  const Eigen::Vector3d in_plane = a.cross(b).cross(a).normalized(), normal = a.cross(b).normalized();
  const Eigen::Vector3d c = a + 0.3 * in_plane + 1e-4 * normal;
  Mesh sliver;
  sliver.vertices_mm = {a.cast<float>(), b.cast<float>(), c.cast<float>()};
  sliver.faces = {{0, 1, 2}};
  // Rays within about 3 degrees of the triangle's direction.
  RayTable rays;
  rays.width_px = rays.height_px = 101;
  const Eigen::Vector3d axis = a.normalized(), side = axis.unitOrthogonal(), up = axis.cross(side);
  for (int v = 0; v < rays.height_px; ++v)
    for (int u = 0; u < rays.width_px; ++u) {
      const double x = (u - 50) * 1e-3, y = (v - 50) * 1e-3;
      rays.ray_camera.push_back((axis + x * side + y * up).normalized().cast<float>());
      rays.active.push_back(1);
    }
  RasterRenderer renderer(1);
  renderer.set_mesh(sliver);
  RenderResult result;
  renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth | c3reg::kRenderPrimitive, &result);
  for (int v = 0; v < rays.height_px; ++v)
    for (int u = 0; u < rays.width_px; ++u) {
      if (result.primitive_id.at<int32_t>(v, u) < 0) continue;
      // A hit must be a ray that meets the triangle (Möller-Trumbore in double, with a margin for float rays).
      const Eigen::Vector3d d = rays.ray_camera[rays.index(u, v)].cast<double>();
      const Eigen::Vector3d e1 = b - a, e2 = c - a, pv = d.cross(e2), tv = -a, qv = tv.cross(e1);
      const double inv = 1 / e1.dot(pv), s = tv.dot(pv) * inv, t_bary = d.dot(qv) * inv, t_mm = e2.dot(qv) * inv;
      INFO("pixel (" << u << ", " << v << ") barycentric " << s << ", " << t_bary << " distance " << t_mm << " mm");
      REQUIRE(s > -0.01);
      REQUIRE(t_bary > -0.01);
      REQUIRE(s + t_bary < 1.01);
      REQUIRE(result.depth_mm.at<float>(v, u) > 70.0);
    }
}

TEST_CASE("raster renderer: a thin triangle seen obliquely is drawn where it is, and nowhere else", "[renderer][raster]") {
  // As above, but its plane passes 3 mm from the camera centre: oblique, not edge-on, so it must be drawn. Rays over
  // its angular bounding box and 20 % beyond; each is classified in double precision (Möller-Trumbore), and a ray
  // clearly inside must hit at the right distance, one clearly outside must miss.
  const Eigen::Vector3d a(7.48, -37.44, 73.11), b = a + Eigen::Vector3d(0.02, -0.17, 0.32);
  const Eigen::Vector3d in_plane = a.cross(b).cross(a).normalized(), normal = a.cross(b).normalized();
  const Eigen::Vector3d c = a + 0.3 * in_plane + 3.0 * normal;
  Mesh thin;
  thin.vertices_mm = {a.cast<float>(), b.cast<float>(), c.cast<float>()};
  thin.faces = {{0, 1, 2}};
  const Eigen::Vector3d axis = ((a + b + c) / 3).normalized(), side = axis.unitOrthogonal(), up = axis.cross(side);
  double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
  for (const Eigen::Vector3d& corner : {a, b, c}) {
    const double x = corner.dot(side) / corner.dot(axis), y = corner.dot(up) / corner.dot(axis);
    x_lo = std::min(x_lo, x), x_hi = std::max(x_hi, x), y_lo = std::min(y_lo, y), y_hi = std::max(y_hi, y);
  }
  const double pad_x = 0.2 * (x_hi - x_lo), pad_y = 0.2 * (y_hi - y_lo);
  RayTable rays;
  rays.width_px = rays.height_px = 121;
  for (int v = 0; v < rays.height_px; ++v)
    for (int u = 0; u < rays.width_px; ++u) {
      const double x = x_lo - pad_x + (x_hi - x_lo + 2 * pad_x) * u / 120.0;
      const double y = y_lo - pad_y + (y_hi - y_lo + 2 * pad_y) * v / 120.0;
      rays.ray_camera.push_back((axis + x * side + y * up).normalized().cast<float>());
      rays.active.push_back(1);
    }
  RasterRenderer renderer(1);
  renderer.set_mesh(thin);
  RenderResult result;
  renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth | c3reg::kRenderPrimitive, &result);
  int inside = 0;
  for (int v = 0; v < rays.height_px; ++v)
    for (int u = 0; u < rays.width_px; ++u) {
      const Eigen::Vector3d d = rays.ray_camera[rays.index(u, v)].cast<double>();
      const Eigen::Vector3d e1 = b - a, e2 = c - a, pv = d.cross(e2), tv = -a, qv = tv.cross(e1);
      const double inv = 1 / e1.dot(pv), s = tv.dot(pv) * inv, t_bary = d.dot(qv) * inv, t_mm = e2.dot(qv) * inv;
      const double margin = std::min({s, t_bary, 1 - s - t_bary});
      const bool hit = result.primitive_id.at<int32_t>(v, u) >= 0;
      INFO("pixel (" << u << ", " << v << ") barycentric " << s << ", " << t_bary << " distance " << t_mm << " mm");
      if (margin > 1e-3) {
        ++inside;
        REQUIRE(hit);
        REQUIRE(result.depth_mm.at<float>(v, u) == Approx(t_mm * d.z()).epsilon(1e-5));
      } else if (margin < -1e-3) {
        REQUIRE_FALSE(hit);
      }
    }
  CHECK(inside > 100);  // the grid spans the thin triangle: a few hundred of its rays fall inside
}

TEST_CASE("raster renderer: tables with one ray, or one row of rays, on a cube face", "[renderer][raster]") {
  // A face holding one ray (or one row) has a field of zero width: its bounding planes must not coincide, or
  // triangles clipped to them are lost. Every ray from inside a closed sphere hits it, at Embree's distance.
  const Mesh sphere = uv_sphere(50.0, 60, 120);
  EmbreeRenderer embree;
  RasterRenderer raster(1);
  embree.set_mesh(sphere);
  raster.set_mesh(sphere);
  const Eigen::Isometry3d T_model_camera = pose(10, -20, 30, Eigen::Vector3d(3, -2, 5));
  int tables = 0;
  for (int i = 0; i < 40; ++i) {
    // A direction per table, on all six faces; then the same as a row of five rays about it.
    const double theta = std::acos(1 - 2 * (i + 0.5) / 40), phi = i * 2.399963;
    const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    const Eigen::Vector3d side = d.unitOrthogonal();
    for (int width : {1, 5}) {
      RayTable rays;
      rays.width_px = width;
      rays.height_px = 1;
      for (int u = 0; u < width; ++u) {
        rays.ray_camera.push_back((d + 0.01 * (u - width / 2) * side).normalized().cast<float>());
        rays.active.push_back(1);
      }
      RenderResult expected, drawn;
      embree.render(rays, T_model_camera, c3reg::kRenderDepth | c3reg::kRenderPrimitive, &expected);
      raster.render(rays, T_model_camera, c3reg::kRenderDepth | c3reg::kRenderPrimitive, &drawn);
      INFO("direction " << d.transpose() << ", " << width << " rays");
      REQUIRE(cv::countNonZero(drawn.primitive_id < 0) == 0);
      const Agreement agreement = compare(expected, drawn);
      CHECK(agreement.disagreeing == 0);
      CHECK(agreement.max_depth_difference_mm < 1e-3);
      ++tables;
    }
  }
  CHECK(tables == 80);
}

TEST_CASE("raster renderer: the Embree renderer's image of the CT colon through C3VD's omnidirectional camera",
          "[renderer][raster]") {
  // The transverse CT colon seen from five points along its centreline, through the Olympus omni model at 1/8 and
  // 1/4 scale (97 degrees off axis at the image corners: rays on five cube faces, triangles clipped at their
  // boundaries). Every pixel must agree with the raycaster.
  const std::string data = std::string(C3REG_SHARED_DATA_DIR) + "/gca-colon";
  INFO("the data folder: " << data);
  REQUIRE(std::ifstream(data + "/transverse.obj"));
  const Mesh colon = c3reg::load_obj(data + "/transverse.obj");
  namespace oly = c3reg::olympus_cf_hq190l;
  auto full = std::make_shared<c3reg::OmniCamera>(oly::kWidthPx, oly::kHeightPx, oly::kCxPx, oly::kCyPx, oly::kA0,
                                                  oly::kA2, oly::kA3, oly::kA4, oly::kC, oly::kD, oly::kE,
                                                  c3reg::StretchConvention::Paper);
  EmbreeRenderer embree;
  RasterRenderer raster;
  embree.set_mesh(colon);
  raster.set_mesh(colon);
  for (double scale : {0.125, 0.25}) {
    const c3reg::ScaledCamera camera(full, scale);
    const RayTable rays = c3reg::make_ray_table(camera, cv::Mat());
    for (double fraction : {0.1, 0.3, 0.5, 0.7, 0.9}) {
      const Eigen::Isometry3d pose_mm =
          c3reg::synth::pose_down_lumen(colon, data + "/transverse_centerline.txt", fraction);
      RenderResult a, b;
      embree.render(rays, pose_mm, c3reg::kRenderAll, &a);
      raster.render(rays, pose_mm, c3reg::kRenderAll, &b);
      const Agreement agreement = compare(a, b);
      INFO("scale " << scale << ", " << fraction << " along the centreline: " << agreement.hits << " hits");
      CHECK(agreement.hits > 0);
      CHECK(agreement.disagreeing == 0);
      CHECK(agreement.max_depth_difference_mm < 1e-3);
      // Normals, shading and hit points follow from the same triangle and distance.
      double worst_normal = 0, worst_shading = 0, worst_hit_mm = 0;
      for (int v = 0; v < a.depth_mm.rows; ++v)
        for (int u = 0; u < a.depth_mm.cols; ++u) {
          if (a.primitive_id.at<int32_t>(v, u) != b.primitive_id.at<int32_t>(v, u)) continue;
          worst_normal = std::max(worst_normal, double((at3(a.normals_camera, u, v) - at3(b.normals_camera, u, v)).norm()));
          worst_shading = std::max(worst_shading, double(std::abs(a.shading.at<float>(v, u) - b.shading.at<float>(v, u))));
          worst_hit_mm =
              std::max(worst_hit_mm, double((at3(a.hit_point_model, u, v) - at3(b.hit_point_model, u, v)).norm()));
        }
      CHECK(worst_normal < 1e-4);
      CHECK(worst_shading < 1e-4);
      CHECK(worst_hit_mm < 1e-2);
    }
  }
}

TEST_CASE("raster renderer: a ray table whose rays or mask change in place is binned again", "[renderer][raster]") {
  // The renderer keeps the bins of the tables it has seen; a table whose rays change at the same address and size
  // (a new camera or mask in the caller's buffer) must not be drawn with the old bins.
  const Mesh plane = plane_z(100.0, 1000.0, false);
  RasterRenderer renderer(1);
  renderer.set_mesh(plane);
  RenderResult before, after;
  SECTION("a wider lens written into the same buffer") {
    RayTable rays = pinhole_rays(48, 36, 40.0);
    renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth, &before);
    const RayTable tilted_source = pinhole_rays(48, 36, 20.0);
    std::copy(tilted_source.ray_camera.begin(), tilted_source.ray_camera.end(), rays.ray_camera.begin());
    renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth, &after);
    RasterRenderer fresh(1);
    fresh.set_mesh(plane);
    RenderResult expected;
    fresh.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth, &expected);
    REQUIRE(identical(after.depth_mm, expected.depth_mm));
    REQUIRE_FALSE(identical(after.depth_mm, before.depth_mm));
  }
  SECTION("a mask changed in one pixel") {
    // 128 x 128 rays: more than the fingerprint's sample of directions, so only a hash of every active flag sees
    // that pixel 1 was masked out.
    RayTable rays = pinhole_rays(128, 128, 100.0);
    renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderPrimitive, &before);
    REQUIRE(before.primitive_id.at<int32_t>(0, 1) >= 0);
    rays.active[1] = 0;
    renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderPrimitive, &after);
    CHECK(after.primitive_id.at<int32_t>(0, 1) < 0);
    CHECK(cv::countNonZero(after.primitive_id != before.primitive_id) == 1);
  }
}

TEST_CASE("raster renderer: broken meshes, parameters and calls are refused", "[renderer][raster]") {
  REQUIRE_THROWS_WITH(RasterRenderer(-1), Catch::Contains("threads -1"));
  REQUIRE_THROWS_WITH(RasterRenderer(0, 0), Catch::Contains("chunk_triangles 0"));
  RasterRenderer renderer;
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
  // The same, for a table whose bins are already cached: it is checked before its fingerprint is taken.
  RayTable cached = rays;
  renderer.render(cached, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth, &result);
  cached.active.pop_back();
  REQUIRE_THROWS_WITH(renderer.render(cached, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth, &result),
                      Catch::Contains("active flags"));
  Mesh not_finite = plane_z(1.0, 1.0, false);
  not_finite.vertices_mm[2].y() = std::nanf("");
  REQUIRE_THROWS_WITH(renderer.set_mesh(not_finite), Catch::Contains("vertex 2") && Catch::Contains("not finite"));
  REQUIRE_THROWS_WITH(renderer.render_occlusion(rays, Eigen::Isometry3d::Identity(), 20.0, &result.depth_mm),
                      Catch::Contains("cannot render occlusion"));
}
