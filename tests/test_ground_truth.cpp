// Ground-truth algorithms on analytic scenes: occlusion (a fold in front of a wall), optical flow (the closed form
// of a roll about the optical axis; reprojection consistency past a fold) and coverage (a camera in a closed box).
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <set>

#include "c3reg/gt/coverage.h"
#include "c3reg/gt/optical_flow.h"
#include "c3reg/mesh.h"
#include "embree_renderer.h"
#include "gt_scenes.h"
#include "olympus_cf_hq190l.h"
#include "omni_camera.h"
#include "pinhole_camera.h"
#include "test_helpers.h"

using c3reg::EmbreeRenderer;
using c3reg::Mesh;
using c3reg::RenderResult;

namespace {

const double kPi = 3.14159265358979323846;

Eigen::Isometry3d roll_about_z(double angle_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// A fold (a 10 x 10 mm plate at z = 20 mm, centred on the axis) in front of a wide wall at z = wall_z.
Mesh fold_and_wall(float wall_z, bool closed_fold) {
  Mesh mesh;
  c3reg_test::add_facing_quad(&mesh, 0, 0, 20, 5, 5, 4);
  if (closed_fold) {  // its back face too (normal +z), as a fold of tissue with two sides
    c3reg_test::add_quad(&mesh, {-5, -5, 21}, {10, 0, 0}, {0, 10, 0}, 4, 4);
  }
  c3reg_test::add_facing_quad(&mesh, 0, 0, wall_z, 200, 200, 8);
  return mesh;
}

// Bilinear sample of a CV_32F image at a sub-pixel position; false if a neighbour is missing (0) or differs from
// the others by more than `smooth_mm` (a silhouette, where interpolation means nothing).
bool sample_smooth(const cv::Mat& depth, const Eigen::Vector2d& p, double smooth_mm, double* value) {
  const int u0 = static_cast<int>(std::floor(p.x())), v0 = static_cast<int>(std::floor(p.y()));
  if (u0 < 0 || v0 < 0 || u0 + 1 >= depth.cols || v0 + 1 >= depth.rows) return false;
  const double a = depth.at<float>(v0, u0), b = depth.at<float>(v0, u0 + 1), c = depth.at<float>(v0 + 1, u0),
               d = depth.at<float>(v0 + 1, u0 + 1);
  const double lo = std::min({a, b, c, d}), hi = std::max({a, b, c, d});
  if (lo <= 0 || hi - lo > smooth_mm) return false;
  const double s = p.x() - u0, t = p.y() - v0;
  *value = (1 - t) * ((1 - s) * a + s * b) + t * ((1 - s) * c + s * d);
  return true;
}

}  // namespace

TEST_CASE("occlusion: a fold in front of a wall marks the fold's pixels and not the wall's", "[gt][occlusion]") {
  const c3reg::PinholeCamera camera(64, 48, 40, 40, 31.5, 23.5);
  const c3reg::RayTable rays = c3reg::make_ray_table(camera, cv::Mat());
  for (bool closed_fold : {false, true}) {
    EmbreeRenderer renderer;
    const Mesh mesh = fold_and_wall(60, closed_fold);
    renderer.set_mesh(mesh);
    RenderResult render;
    renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth, &render);
    cv::Mat occlusion;
    renderer.render_occlusion(rays, Eigen::Isometry3d::Identity(), 100, &occlusion);
    REQUIRE(occlusion.type() == CV_8U);
    int fold_pixels = 0, wall_pixels = 0;
    for (int v = 0; v < 48; ++v)
      for (int u = 0; u < 64; ++u) {
        const float z = render.depth_mm.at<float>(v, u);
        const bool on_fold = std::abs(z - 20.f) < 1e-3f;
        CHECK(occlusion.at<uint8_t>(v, u) == (on_fold ? 255 : 0));
        (on_fold ? fold_pixels : wall_pixels) += 1;
      }
    // The fold covers |x|, |y| < 5 mm at 20 mm: 20 px square of the 64 x 48 image.
    CHECK(fold_pixels == 400);
    CHECK(wall_pixels == 64 * 48 - 400);
  }
}

TEST_CASE("occlusion: a surface beyond the range is not occluded, nor is one seen through nothing", "[gt][occlusion]") {
  const c3reg::PinholeCamera camera(64, 48, 40, 40, 31.5, 23.5);
  const c3reg::RayTable rays = c3reg::make_ray_table(camera, cv::Mat());
  EmbreeRenderer renderer;
  const Mesh mesh = fold_and_wall(150, true);  // the wall is 150 mm away: outside C3VD's 100 mm
  renderer.set_mesh(mesh);
  cv::Mat occlusion;
  renderer.render_occlusion(rays, Eigen::Isometry3d::Identity(), 100, &occlusion);
  CHECK(cv::countNonZero(occlusion) == 0);
  renderer.render_occlusion(rays, Eigen::Isometry3d::Identity(), 200, &occlusion);
  CHECK(cv::countNonZero(occlusion) == 400);
  // Seen from behind the wall, looking away from everything: no hit, no occlusion.
  Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
  behind.translation() = Eigen::Vector3d(0, 0, 300);
  renderer.render_occlusion(rays, behind, 200, &occlusion);
  CHECK(cv::countNonZero(occlusion) == 0);
}

TEST_CASE("flow: a roll about the optical axis gives the analytic rotation field (pinhole and omni)", "[gt][flow]") {
  // For a camera rolled by theta about its axis, the previous frame sees a current pixel's point at
  // c + R(theta) (p - c) for any radially symmetric lens: pinhole, and omni with an identity stretch matrix.
  namespace ol = c3reg::olympus_cf_hq190l;
  const double s = 0.1;  // a tenth of the Olympus frame keeps the test fast; rays as c3reg's ScaledCamera scales them
  const c3reg::OmniCamera omni(135, 108, (ol::kCxPx + 0.5) * s - 0.5, (ol::kCyPx + 0.5) * s - 0.5, ol::kA0 * s,
                               ol::kA2 / s, ol::kA3 / (s * s), ol::kA4 / (s * s * s), 1.0, 0.0, 0.0);
  const c3reg::PinholeCamera pinhole(80, 60, 50, 50, 39.5, 29.5);
  EmbreeRenderer renderer;
  Mesh wall;
  c3reg_test::add_facing_quad(&wall, 0, 0, 30, 400, 400, 4);
  renderer.set_mesh(wall);
  for (const c3reg::CameraModel* camera : {static_cast<const c3reg::CameraModel*>(&pinhole),
                                           static_cast<const c3reg::CameraModel*>(&omni)}) {
    const c3reg::RayTable rays = c3reg::make_ray_table(*camera, cv::Mat());
    const double theta = 5 * kPi / 180;
    const Eigen::Isometry3d T_model_previous = Eigen::Isometry3d::Identity();
    // The current camera is the previous one rolled by theta: a current-frame point P is Rz(theta) P in the
    // previous camera, so its pixel there is p rotated by theta about the centre.
    const Eigen::Isometry3d T_model_current = roll_about_z(theta);
    RenderResult previous, current;
    renderer.render(rays, T_model_previous, c3reg::kRenderDepth, &previous);
    renderer.render(rays, T_model_current, c3reg::kRenderDepth, &current);
    const cv::Mat flow = c3reg::gt::optical_flow_to_previous(*camera, rays, current.depth_mm,
                                                             T_model_previous.inverse() * T_model_current, previous.depth_mm);
    REQUIRE(flow.type() == CV_32FC2);
    Eigen::Vector2d centre;
    REQUIRE(camera->project(Eigen::Vector3d(0, 0, 1), &centre));
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(theta).toRotationMatrix();
    const int W = camera->width_px(), H = camera->height_px();
    int with_value = 0;
    double worst_px = 0;
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const Eigen::Vector2d p(u, v);
        const Eigen::Vector2d expected = centre + R * (p - centre) - p;
        const Eigen::Vector2d moved = p + expected;
        const bool inside = moved.x() > -0.5 && moved.y() > -0.5 && moved.x() < W - 0.5 && moved.y() < H - 0.5;
        const cv::Vec2f f = flow.at<cv::Vec2f>(v, u);
        const bool has_value = std::isfinite(f[0]);
        if (current.depth_mm.at<float>(v, u) <= 0.f) {  // omni pixels beyond 90 degrees see nothing ahead
          CHECK_FALSE(has_value);
          continue;
        }
        // Points rotated out of the image have no value; within half a pixel of the border either is right.
        const double border = std::min({moved.x() + 0.5, moved.y() + 0.5, W - 0.5 - moved.x(), H - 0.5 - moved.y()});
        if (std::abs(border) > 0.5) CHECK(has_value == inside);
        if (!has_value) continue;
        ++with_value;
        worst_px = std::max(worst_px, (Eigen::Vector2d(f[0], f[1]) - expected).norm());
      }
    INFO("camera " << W << "x" << H << ", worst flow error " << worst_px << " px over " << with_value << " pixels");
    CHECK(worst_px < 1e-3);  // float depth and float rays; the maths is exact
    CHECK(with_value > W * H / 2);
  }
}

TEST_CASE("flow: warping the previous frame's depth with the flow gives back the current points", "[gt][flow]") {
  // The camera slides sideways and turns a little past a fold: the wall behind the fold's edge appears and
  // disappears. Where the flow has a value, the previous frame's surface at p + flow (its depth unprojected) must be
  // the current pixel's point; where the point was hidden by the fold, there must be no value.
  const c3reg::PinholeCamera camera(96, 72, 60, 60, 47.5, 35.5);
  const c3reg::RayTable rays = c3reg::make_ray_table(camera, cv::Mat());
  EmbreeRenderer renderer;
  const Mesh mesh = fold_and_wall(45, true);
  renderer.set_mesh(mesh);
  Eigen::Isometry3d T_model_previous = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_model_current = Eigen::Isometry3d::Identity();
  T_model_current.linear() = Eigen::AngleAxisd(0.03, Eigen::Vector3d(0.2, 1, 0).normalized()).toRotationMatrix();
  T_model_current.translation() = Eigen::Vector3d(1.5, -0.5, 0.8);
  RenderResult previous, current;
  renderer.render(rays, T_model_previous, c3reg::kRenderDepth, &previous);
  renderer.render(rays, T_model_current, c3reg::kRenderDepth, &current);
  const Eigen::Isometry3d T_previous_current = T_model_previous.inverse() * T_model_current;
  const cv::Mat flow =
      c3reg::gt::optical_flow_to_previous(camera, rays, current.depth_mm, T_previous_current, previous.depth_mm);
  int checked = 0, hidden = 0;
  double worst_px = 0;
  for (int v = 0; v < 72; ++v)
    for (int u = 0; u < 96; ++u) {
      const float z = current.depth_mm.at<float>(v, u);
      REQUIRE(z > 0.f);  // the wall fills the view
      const cv::Vec2f f = flow.at<cv::Vec2f>(v, u);
      const Eigen::Vector3d P_current = rays.ray_camera[rays.index(u, v)].cast<double>() * (z / rays.ray_camera[rays.index(u, v)].z());
      const Eigen::Vector3d P_previous = T_previous_current * P_current;
      if (!std::isfinite(f[0])) {
        // No value: the point must be outside the previous image or hidden there (seen nearer).
        Eigen::Vector2d q;
        REQUIRE(camera.project(P_previous, &q));
        const int qu = static_cast<int>(std::lround(q.x())), qv = static_cast<int>(std::lround(q.y()));
        if (qu >= 0 && qv >= 0 && qu < 96 && qv < 72) {
          CHECK(previous.depth_mm.at<float>(qv, qu) < P_previous.z() - 0.5);
          ++hidden;
        }
        continue;
      }
      double z_previous;
      const Eigen::Vector2d q(u + f[0], v + f[1]);
      if (!sample_smooth(previous.depth_mm, q, 0.5, &z_previous)) continue;
      Eigen::Vector3d ray;
      REQUIRE(camera.unproject(q, &ray));
      const Eigen::Vector3d back_in_current = T_previous_current.inverse() * (ray * (z_previous / ray.z()));
      Eigen::Vector2d p_back;
      REQUIRE(camera.project(back_in_current, &p_back));
      worst_px = std::max(worst_px, (p_back - Eigen::Vector2d(u, v)).norm());
      ++checked;
    }
  INFO(checked << " pixels checked, " << hidden << " hidden in the previous frame, worst " << worst_px << " px");
  CHECK(checked > 96 * 72 / 2);
  CHECK(hidden > 20);  // the wall strip uncovered by the slide
  CHECK(worst_px < 0.05);
}

TEST_CASE("coverage: a camera in a closed box covers exactly the faces it can see", "[gt][coverage]") {
  // A 20 mm cube around the camera, 8 x 8 cells a wall (2.5 mm). The 200 x 200 px pinhole with f = 160 px sees the
  // wall 10 mm ahead out to |x|, |y| = 6.25 mm, the middle of a cell: the central 6 x 6 cells of the wall it faces
  // (minus the one triangle of each corner cell that the seen square misses), and nothing of the other walls.
  Mesh box;
  std::vector<int> wall_first_face;
  const float h = 10;
  // Walls at z = +h, x = +h, z = -h, x = -h, y = +h, y = -h, each wound to face the inside.
  wall_first_face.push_back(c3reg_test::add_quad(&box, {-h, -h, h}, {0, 2 * h, 0}, {2 * h, 0, 0}, 8, 8));
  wall_first_face.push_back(c3reg_test::add_quad(&box, {h, -h, -h}, {0, 0, 2 * h}, {0, 2 * h, 0}, 8, 8));
  wall_first_face.push_back(c3reg_test::add_quad(&box, {-h, -h, -h}, {2 * h, 0, 0}, {0, 2 * h, 0}, 8, 8));
  wall_first_face.push_back(c3reg_test::add_quad(&box, {-h, -h, -h}, {0, 2 * h, 0}, {0, 0, 2 * h}, 8, 8));
  wall_first_face.push_back(c3reg_test::add_quad(&box, {-h, h, -h}, {0, 0, 2 * h}, {2 * h, 0, 0}, 8, 8));
  wall_first_face.push_back(c3reg_test::add_quad(&box, {-h, -h, -h}, {2 * h, 0, 0}, {0, 0, 2 * h}, 8, 8));
  const c3reg::PinholeCamera camera(200, 200, 160, 160, 99.5, 99.5);
  const c3reg::RayTable rays = c3reg::make_ray_table(camera, cv::Mat());
  EmbreeRenderer renderer;
  renderer.set_mesh(box);
  // Frame 1 looks along +z; frame 2 is turned 90 degrees about y and looks along +x.
  Eigen::Isometry3d look_x = Eigen::Isometry3d::Identity();
  look_x.linear() = Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  c3reg::gt::CoverageMap coverage(box.faces.size(), 100);
  for (const Eigen::Isometry3d& pose : {Eigen::Isometry3d(Eigen::Isometry3d::Identity()), look_x}) {
    RenderResult render;
    renderer.render(rays, pose, c3reg::kRenderDepth | c3reg::kRenderPrimitive, &render);
    coverage.add_frame(render.primitive_id, render.depth_mm);
  }
  // Expected: the faces of walls 0 (z = +h) and 1 (x = +h) that meet the seen square, which spans [1.5, 6.5] cells
  // along both of the wall's grid axes. In cell (i, j) the seen part spans a along u and b along v (cell units);
  // its first triangle is v <= u, its second v >= u, so the four corner cells each lose one.
  std::set<int> expected;
  for (int wall : {0, 1})
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        const double a_lo = std::max(0.0, 1.5 - i), a_hi = std::min(1.0, 6.5 - i);
        const double b_lo = std::max(0.0, 1.5 - j), b_hi = std::min(1.0, 6.5 - j);
        if (!(a_lo < a_hi && b_lo < b_hi)) continue;
        const int cell_first = wall_first_face[wall] + 2 * (j * 8 + i);
        if (b_lo < a_hi) expected.insert(cell_first);
        if (a_lo < b_hi) expected.insert(cell_first + 1);
      }
  REQUIRE(expected.size() == 2 * (6 * 6 * 2 - 2));
  std::set<int> observed;
  for (std::size_t f = 0; f < box.faces.size(); ++f)
    if (coverage.observed()[f]) observed.insert(static_cast<int>(f));
  CHECK(observed == expected);
  const c3reg::gt::CoverageSummary summary = c3reg::gt::summarize_coverage(box, coverage.observed());
  CHECK(summary.faces_observed == expected.size());
  CHECK(summary.area_total_mm2 == Approx(6 * 400.0));
  CHECK(summary.area_observed_mm2 == Approx(expected.size() * 2.5 * 2.5 / 2));

  // A depth limit nearer than the walls (10 mm away) sees nothing.
  c3reg::gt::CoverageMap near_only(box.faces.size(), 5);
  RenderResult render;
  renderer.render(rays, Eigen::Isometry3d::Identity(), c3reg::kRenderDepth | c3reg::kRenderPrimitive, &render);
  near_only.add_frame(render.primitive_id, render.depth_mm);
  CHECK(std::count(near_only.observed().begin(), near_only.observed().end(), 1) == 0);
}

TEST_CASE("coverage: files carry the labels (PLY per-face, OBJ readable again) and the summary", "[gt][coverage]") {
  Mesh mesh;
  c3reg_test::add_facing_quad(&mesh, 0, 0, 10, 5, 5, 2);  // 8 faces of 12.5 mm^2
  std::vector<uint8_t> observed = {1, 1, 0, 0, 0, 1, 0, 0};
  c3reg_test::TempDir dir("coverage_files");
  c3reg::gt::write_coverage(mesh, observed, dir.path(), "test");
  const Mesh again = c3reg::load_obj(dir / "coverage_mesh.obj");
  CHECK(again.faces.size() == 8);
  CHECK(again.vertices_mm.size() == mesh.vertices_mm.size());
  for (std::size_t f = 0; f < 8; ++f) CHECK(again.faces[f] == mesh.faces[f]);  // original order kept

  std::ifstream ply(dir / "coverage_mesh.ply", std::ios::binary);
  std::string line, header;
  while (std::getline(ply, line) && line != "end_header") header += line + "\n";
  CHECK(header.find("element face 8") != std::string::npos);
  CHECK(header.find("property uchar red") != std::string::npos);
  std::vector<char> vertices(mesh.vertices_mm.size() * 12);
  ply.read(vertices.data(), static_cast<std::streamsize>(vertices.size()));
  for (std::size_t f = 0; f < 8; ++f) {
    unsigned char record[17];
    ply.read(reinterpret_cast<char*>(record), 17);
    REQUIRE(ply.good());
    CHECK(record[0] == 3);
    CHECK(record[16] == (observed[f] ? c3reg::gt::kCoverageObserved : c3reg::gt::kCoverageUnobserved));
    CHECK(record[13] == (observed[f] ? 200 : 220));  // red
  }
  const YAML::Node summary = YAML::LoadFile(dir / "coverage.yaml");
  CHECK(summary["faces_observed"].as<int>() == 3);
  CHECK(summary["observed_fraction_area"].as<double>() == Approx(3.0 / 8));
}
