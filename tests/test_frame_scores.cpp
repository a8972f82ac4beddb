// The per-frame scores of the quality report: where a frame's own loss would put its camera (closed-form
// parabolas), and on an analytic scene, that the frames whose pose is off by more than the tolerance are the
// suspect ones, and no others.
#include <catch2/catch.hpp>
#include <cmath>

#include "c3reg/quality/frame_scores.h"
#include "c3reg/transform.h"
#include "edge_scene.h"

namespace {

// The probes of a frame whose loss along axis i is curvature·(x − minimum[i])², x in probe steps.
std::array<double, c3reg::kFrameProbeCount> parabola_probes(const std::array<double, 6>& minimum_steps,
                                                           double curvature = 1) {
  std::array<double, c3reg::kFrameProbeCount> c{};
  auto L = [&](int i, double x) { return curvature * (x - minimum_steps[i]) * (x - minimum_steps[i]); };
  // The loss at the result is the same for every axis only when each axis's term is added: use the sum.
  double at_result = 0;
  for (int i = 0; i < 6; ++i) at_result += L(i, 0);
  c[0] = at_result;
  for (int i = 0; i < 6; ++i) {
    c[1 + 2 * i] = at_result - L(i, 0) + L(i, 1);
    c[2 + 2 * i] = at_result - L(i, 0) + L(i, -1);
  }
  return c;
}

}  // namespace

TEST_CASE("frame scores: the shift is the parabola's minimum in tolerances, beyond it only past the tolerance",
          "[quality][frame_scores]") {
  // Minima at 0.2, −0.4, 0.6 and −0.9 probe steps; the probe step is twice the tolerance.
  const auto costs = parabola_probes({0.2, -0.4, 0.6, -0.9, 0, 0.49});
  const c3reg::FrameOwnMinimum m = c3reg::frame_own_minimum(costs.data(), c3reg::kFrameDropFraction);
  const std::array<double, 6> expected{0.4, -0.8, 1.2, -1.8, 0, 0.98};
  // Along an axis with its minimum at o steps, the lower probe sits 2|o| − 1 below the result (a drop when |o| is
  // past half a step, the tolerance), and the steepest rise is 1 + 2·0.9 = 2.8, the −0.9 axis's far probe.
  const double rise = 2.8;
  for (int i = 0; i < 6; ++i) {
    INFO("axis " << i);
    CHECK(m.shift[i] == Approx(expected[i]).margin(1e-12));
    CHECK(m.beyond[i] == (std::abs(expected[i]) - 1 > c3reg::kFrameDropFraction * rise));
  }
  CHECK(m.drop == Approx((1.8 - 1) / rise));
  CHECK(m.beyond[3]);  // the −0.9 axis itself: 1.8 tolerances, well past the tolerance
  // Beyond the probe step the parabola is not extrapolated: the shift says "at least a step" (2 tolerances).
  const auto far = parabola_probes({3, -5, 0, 0, 0, 0});
  const c3reg::FrameOwnMinimum f = c3reg::frame_own_minimum(far.data(), c3reg::kFrameDropFraction);
  CHECK(f.shift[0] == 2);
  CHECK(f.shift[1] == -2);
  CHECK((f.beyond[0] && f.beyond[1] && !f.beyond[2]));
}

TEST_CASE("frame scores: a flat axis's rounding is not a preferred move, a falling concave one is", "[quality][frame_scores]") {
  // Axes 0-4 are well constrained (minimum at the result); axis 5 is flat but for a rounding of 1e-4 of the rise.
  auto costs = parabola_probes({0, 0, 0, 0, 0, 0});
  costs[11] = costs[0] - 1e-4;  // tz+ a hair below the result
  costs[12] = costs[0] + 1e-4;
  c3reg::FrameOwnMinimum m = c3reg::frame_own_minimum(costs.data(), c3reg::kFrameDropFraction);
  CHECK(!m.beyond[5]);
  CHECK(m.shift[5] == 0);  // flat but for its staircase: no shift to report
  CHECK(m.drop == Approx(1e-4));
  // The same axis falling by a quarter of the steepest rise, with no convexity: the frame wants to move along it.
  costs[11] = costs[0] - 0.25;
  costs[12] = costs[0] - 0.25;
  m = c3reg::frame_own_minimum(costs.data(), c3reg::kFrameDropFraction);
  CHECK(m.beyond[5]);
  CHECK(m.shift[5] == 2);  // both sides equally low: the + side is named
  // A frame whose loss rises nowhere holds no evidence, whatever its rounding.
  std::array<double, c3reg::kFrameProbeCount> flat{};
  flat.fill(0.5);
  flat[3] = 0.5 - 1e-12;
  m = c3reg::frame_own_minimum(flat.data(), c3reg::kFrameDropFraction);
  CHECK(m.drop == 0);
  for (int i = 0; i < 6; ++i) CHECK((!m.beyond[i] && m.shift[i] == 0));
}

TEST_CASE("frame scores: frames whose pose is off by more than the tolerance are suspect, and only they",
          "[quality][frame_scores]") {
  // Eight frames along a wall with a box standing out of it, the targets rendered at the true poses. The poses
  // given to the scoring are the truth except for frames 3 and 4, where the "pose log" is off.
  const c3reg_test::Scene scene;
  auto camera = std::make_shared<const c3reg::PinholeCamera>(scene.camera);
  std::vector<Eigen::Isometry3d> T_world_camera_true;
  std::vector<cv::Mat> targets;
  for (int f = 0; f < 8; ++f) {
    Eigen::Isometry3d T_model_camera = Eigen::Isometry3d::Identity();
    T_model_camera.translation() = Eigen::Vector3d(-7 + 2 * f, 1 + 0.5 * f, 0);
    T_world_camera_true.push_back(scene.T_world_model * T_model_camera);
    c3reg::RenderResult r;
    scene.renderer.render(c3reg::make_ray_table(scene.camera, cv::Mat()), T_model_camera, c3reg::kRenderDepth, &r);
    targets.push_back(r.depth_mm.clone());
  }
  const std::vector<int> frames{0, 1, 2, 3, 4, 5, 6, 7}, keyframes{0, 7};
  c3reg::EdgeSettings edges;
  edges.sigma_px = 2;
  c3reg::FrameScoreSettings settings;
  settings.scale = 1;  // tolerances 0.5 deg and 0.5 mm: the probes move the box's outline by about 2 px
  auto score = [&](const Eigen::Vector3d& error_mm, double error_deg) {
    std::vector<Eigen::Isometry3d> poses = T_world_camera_true;
    for (int f : {3, 4}) {
      poses[f].translation() += error_mm;
      poses[f].rotate(Eigen::AngleAxisd(error_deg * M_PI / 180, Eigen::Vector3d::UnitY()));
    }
    return c3reg::score_frames(scene.renderer, scene.loss, camera, cv::Mat(), edges, c3reg::FeatureDomain::Depth,
                               settings, frames, keyframes, poses, [&](int f) { return targets[f]; },
                               scene.T_world_model, 1);
  };
  SECTION("every pose right: no frame is suspect") {
    const c3reg::FrameScores s = score(Eigen::Vector3d::Zero(), 0);
    CHECK(s.suspect_count() == 0);
    for (const auto& m : s.own_minimum)
      for (int i = 0; i < 6; ++i) CHECK(std::abs(m.shift[i]) <= 1);
  }
  SECTION("two poses 2 mm off sideways: those two, with their own minimum on the side of the truth") {
    const c3reg::FrameScores s = score(Eigen::Vector3d(2, 0, 0), 0);
    for (int f = 0; f < 8; ++f) CHECK(s.suspect[f] == (f == 3 || f == 4));
    // The camera (aligned with the world here) sits 2 mm too far along +x: its own loss moves it back.
    CHECK(s.own_minimum[3].shift[3] < -1);
    CHECK(s.own_minimum[4].shift[3] < -1);
  }
  SECTION("two poses turned by 1.5 deg: those two, their own minimum turned back") {
    const c3reg::FrameScores s = score(Eigen::Vector3d::Zero(), 1.5);
    for (int f = 0; f < 8; ++f) CHECK(s.suspect[f] == (f == 3 || f == 4));
    CHECK(s.own_minimum[3].shift[1] < -1);  // turned by +1.5 deg about the camera's y axis (beta)
    CHECK(s.own_minimum[4].shift[1] < -1);
  }
  SECTION("two poses 0.2 mm off, within the tolerance: no frame is suspect") {
    const c3reg::FrameScores s = score(Eigen::Vector3d(0.2, -0.1, 0), 0);
    CHECK(s.suspect_count() == 0);
  }
}
