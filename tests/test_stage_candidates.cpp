// The starts a coarse stage hands the next: best first, none inside another's box, non-finite losses dropped.
#include <catch2/catch.hpp>

#include <limits>

#include "c3reg/stage_candidates.h"

namespace {
// A transform displaced from T by params d about the pivot (the registration's parametrization).
Eigen::Isometry3d displaced(const Eigen::Isometry3d& T, const Eigen::Vector3d& pivot, const c3reg::TransformParams& d) {
  const Eigen::Translation3d P(pivot);
  return T * P * c3reg::transform_from_params(d) * P.inverse();
}
}  // namespace

TEST_CASE("distinct_best_points keeps the best point of each box, best first", "[registration]") {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(-150, 80, 400);  // a CT-like origin far from the pivot
  const Eigen::Vector3d pivot(20, -10, 480);
  c3reg::TransformParams separation;
  separation << 0.025, 0.025, 0.025, 1.875, 1.875, 1.875;
  auto at = [&](double alpha, double tx) {
    c3reg::TransformParams d = c3reg::TransformParams::Zero();
    d[0] = alpha;
    d[3] = tx;
    return displaced(T, pivot, d);
  };
  std::vector<c3reg::EvaluatedPoint> points{
      {at(0, 0), 0.50},                                        // the best
      {at(0.01, 1.0), 0.51},                                   // inside its box in every parameter: dropped
      {at(0.03, 0), 0.55},                                     // 0.03 rad away in alpha: distinct
      {at(0, 2.0), 0.53},                                      // 2 mm away in tx: distinct, and better than the above
      {at(0.5, 9), std::numeric_limits<double>::quiet_NaN()},  // never kept
      {at(0.02, 1.9), 0.54},                                   // inside the 2 mm point's box: dropped
      {at(-0.2, -9), 0.60},
  };
  const auto kept = c3reg::distinct_best_points(points, 3, pivot, separation);
  REQUIRE(kept.size() == 3);
  CHECK(kept[0].loss == 0.50);
  CHECK(kept[1].loss == 0.53);
  CHECK(kept[2].loss == 0.55);
  CHECK((kept[1].T_world_model.matrix() - at(0, 2.0).matrix()).norm() < 1e-12);
  // With room for all, the far point comes last and the NaN never does.
  const auto all = c3reg::distinct_best_points(points, 10, pivot, separation);
  REQUIRE(all.size() == 4);
  CHECK(all.back().loss == 0.60);
  // One start: just the best.
  REQUIRE(c3reg::distinct_best_points(points, 1, pivot, separation).size() == 1);
}

TEST_CASE("distinct_best_points measures separation about the pivot, not the model's origin", "[registration]") {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d pivot(0, 0, 500);
  c3reg::TransformParams separation;
  separation << 0.025, 0.025, 0.025, 1.875, 1.875, 1.875;
  // 0.01 rad about the pivot: within the box about the pivot. About the origin it would read as 5 mm of translation.
  c3reg::TransformParams d = c3reg::TransformParams::Zero();
  d[1] = 0.01;
  const Eigen::Translation3d P(pivot);
  std::vector<c3reg::EvaluatedPoint> points{{T, 0.1}, {T * P * c3reg::transform_from_params(d) * P.inverse(), 0.2}};
  CHECK(c3reg::distinct_best_points(points, 2, pivot, separation).size() == 1);
  CHECK(c3reg::distinct_best_points(points, 2, Eigen::Vector3d::Zero(), separation).size() == 2);
}
