// The registration objective: the unit box maps to bounds about the centre, rotations turn about the keyframe
// cameras (not the model's origin), and the loss is least at the transform the targets were rendered with.
#include <catch2/catch.hpp>

#include <atomic>

#include "c3reg/edge_objective.h"
#include "edge_scene.h"

using c3reg_test::Scene;

TEST_CASE("edge objective: unit box round trip, and rotations keep the keyframe cameras' centre in place") {
  Scene scene;
  c3reg::EdgeObjective objective = scene.objective(scene.T_world_model);
  Eigen::VectorXd x(6);
  x << 0.3, -0.2, 0.5, 0.1, -0.4, 0.25;
  CHECK((objective.unit_point(objective.model_transform(x)) - x).norm() < 1e-9);
  Eigen::VectorXd rotation_only(6);
  rotation_only << 0.5, -0.5, 0.5, 0, 0, 0;
  const Eigen::Vector3d pivot_model(0, 2, 0);  // mean of the three camera positions
  const Eigen::Vector3d moved = objective.model_transform(rotation_only) * pivot_model;
  CHECK((moved - scene.T_world_model * pivot_model).norm() < 1e-9);
}

TEST_CASE("edge objective: the seen-surface pivot is the centroid of what the keyframes see, and stays in place") {
  Scene scene;
  c3reg::EdgeSettings edges;
  edges.sigma_px = 2;
  const c3reg::EdgeObjective objective(scene.renderer, scene.loss, scene.camera, cv::Mat(), edges, scene.T_world_camera,
                                       scene.target, scene.T_world_model, scene.half_range, 1,
                                       c3reg::FeatureDomain::Depth, c3reg::RotationPivot::SeenSurface);
  const Eigen::Vector3d pivot = objective.pivot_model_mm();
  // The cameras sit at x = -6, 0, 6 about a scene symmetric in x, so the centroid has x = 0; every hit lies on the
  // box's face (z = 40), its sides or the wall (z = 60), so 40 < z < 60; the cameras' own pivot is (0, 2, 0).
  CHECK(std::abs(pivot.x()) < 1e-3);
  CHECK(pivot.z() > 40);
  CHECK(pivot.z() < 60);
  // Each camera sees y in 2 ± 30 at the wall (f = 120 px over half a height of 60 px): the centroid lies inside.
  CHECK(std::abs(pivot.y() - 2) < 30);
  Eigen::VectorXd rotation_only(6);
  rotation_only << 0.5, -0.5, 0.5, 0, 0, 0;
  const Eigen::Vector3d moved = objective.model_transform(rotation_only) * pivot;
  CHECK((moved - scene.T_world_model * pivot).norm() < 1e-9);
  CHECK((objective.unit_point(objective.model_transform(rotation_only)) - rotation_only).norm() < 1e-9);
  CHECK(c3reg::rotation_pivot_from_name("seen") == c3reg::RotationPivot::SeenSurface);
  CHECK_THROWS_WITH(c3reg::rotation_pivot_from_name("origin"), Catch::Contains("expected cameras or seen"));
}

TEST_CASE("edge objective: the loss is least at the transform the targets were rendered with") {
  Scene scene;
  c3reg::EdgeObjective objective = scene.objective(scene.T_world_model);
  std::vector<Eigen::VectorXd> xs;
  xs.push_back(Eigen::VectorXd::Zero(6));
  for (int i = 0; i < 6; ++i)
    for (double step : {-0.3, 0.3}) {
      Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
      x[i] = step;
      xs.push_back(x);
    }
  std::vector<double> costs = objective.evaluate(xs);
  for (std::size_t i = 1; i < costs.size(); ++i) {
    INFO("candidate " << i);
    CHECK(costs[i] > costs[0]);
  }
  // A single candidate (run serially, the renderer parallel inside) scores exactly as in a population.
  CHECK(objective.evaluate({xs[3]})[0] == Approx(costs[3]).epsilon(1e-12));
}

TEST_CASE("edge objective, colour domain: lit renders, least at the transform the target frames were lit with") {
  // Target frames are the renderer's own shading lit from the camera (what a textureless phantom would look like),
  // times an exposure gain of 3 that the log makes irrelevant.
  Scene scene;
  std::vector<cv::Mat> frames;
  {
    c3reg::EdgeObjective depth_objective = scene.objective(scene.T_world_model);
    for (std::size_t k = 0; k < scene.T_world_camera.size(); ++k) {
      c3reg::RenderResult r;
      c3reg::KeyframeFeatures f;
      depth_objective.render_keyframe(scene.T_world_model, k, &r, &f);
      cv::Mat lit;
      c3reg::EdgeObjective colour(scene.renderer, scene.loss, scene.camera, cv::Mat(), c3reg::EdgeSettings{},
                                  scene.T_world_camera, scene.target, scene.T_world_model, scene.half_range, 1,
                                  c3reg::FeatureDomain::Colour);
      frames.push_back(colour.rendered_image(r, &lit) * 3.0);
    }
  }
  c3reg::EdgeSettings edges;
  edges.sigma_px = 2;
  // The box at 40 mm before the wall at 60 mm is an intensity ratio of (60/40)² = 2.25 (log 0.81, 0.41 per pixel):
  // a gentler step than the defaults keep, which want a colon fold's rim against its dark far side.
  edges.intensity_canny_low = 0.15;
  edges.intensity_canny_high = 0.3;
  c3reg::EdgeObjective objective(scene.renderer, scene.loss, scene.camera, cv::Mat(), edges, scene.T_world_camera,
                                 frames, scene.T_world_model, scene.half_range, 1, c3reg::FeatureDomain::Colour);
  CHECK(objective.render_outputs() == (c3reg::kRenderDepth | c3reg::kRenderShading));
  // The box's outline is an edge of the lit frame (brighter box in front of the far wall, inverse square).
  CHECK(cv::countNonZero(objective.keyframes()[1].target.edges) > 100);
  std::vector<Eigen::VectorXd> xs{Eigen::VectorXd::Zero(6)};
  for (int i = 0; i < 6; ++i) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
    x[i] = 0.3;
    xs.push_back(x);
  }
  const std::vector<double> costs = objective.evaluate(xs);
  for (std::size_t i = 1; i < costs.size(); ++i) {
    INFO("candidate " << i);
    CHECK(costs[i] > costs[0]);
  }
}

TEST_CASE("edge objective, colour domain: a loss that reads depth is refused") {
  Scene scene;
  struct DepthReader : c3reg::EdgeProductLoss {
    unsigned needs() const override { return c3reg::kNeedDepth; }
  } depth_loss;
  CHECK_THROWS_WITH(c3reg::EdgeObjective(scene.renderer, depth_loss, scene.camera, cv::Mat(), c3reg::EdgeSettings{},
                                         scene.T_world_camera, scene.target, scene.T_world_model, scene.half_range, 1,
                                         c3reg::FeatureDomain::Colour),
                    Catch::Contains("colour domain") && Catch::Contains("--set loss=edge_product"));
}

TEST_CASE("edge objective: each keyframe's target is prepared once and every cost gets its own", "[objective]") {
  Scene scene;
  // Prepares the target's edge count; costs read it and compare the render's edges with it. Asks the target for
  // edges only and every render for depth only, so the two sets of needs are kept apart.
  struct TargetEdgeCount final : c3reg::LossTarget {
    int edges = 0;
  };
  struct PreparingLoss final : c3reg::Loss {
    unsigned needs() const override { return c3reg::kNeedDepth; }
    unsigned target_needs() const override { return c3reg::kNeedEdges; }
    std::shared_ptr<const c3reg::LossTarget> prepare(const c3reg::KeyframeFeatures& target) const override {
      ++prepared_count;
      auto p = std::make_shared<TargetEdgeCount>();
      p->edges = cv::countNonZero(target.edges);
      return p;
    }
    double cost(const c3reg::KeyframeFeatures& rendered, const c3reg::KeyframeFeatures&,
                const c3reg::LossTarget* prepared) const override {
      if (!prepared || !rendered.edges.empty() || rendered.depth_mm.empty()) return -1;  // flagged below
      return static_cast<const TargetEdgeCount&>(*prepared).edges;
    }
    double cost(const c3reg::KeyframeFeatures& rendered, const c3reg::KeyframeFeatures& target) const override {
      return cost(rendered, target, prepare(target).get());
    }
    mutable std::atomic<int> prepared_count{0};
  } loss;
  c3reg::EdgeObjective objective(scene.renderer, loss, scene.camera, cv::Mat(), c3reg::EdgeSettings{}, scene.T_world_camera,
                                 scene.target, scene.T_world_model, scene.half_range, 1);
  CHECK(loss.prepared_count == 3);
  double mean_edges = 0;
  for (const auto& kf : objective.keyframes()) mean_edges += cv::countNonZero(kf.target.edges) / 3.0;
  REQUIRE(mean_edges > 50);
  const std::vector<double> costs = objective.evaluate(std::vector<Eigen::VectorXd>(8, Eigen::VectorXd::Zero(6)));
  for (double c : costs) CHECK(c == Approx(mean_edges));
  CHECK(loss.prepared_count == 3);  // 24 costs, no more preparing
}
