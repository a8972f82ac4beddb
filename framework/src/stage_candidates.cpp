// Distinct starts for the next stage (see stage_candidates.h).
#include "c3reg/stage_candidates.h"

#include <algorithm>
#include <cmath>

namespace c3reg {

std::vector<EvaluatedPoint> distinct_best_points(std::vector<EvaluatedPoint> points, std::size_t n,
                                                 const Eigen::Vector3d& pivot_model_mm,
                                                 const TransformParams& separation) {
  points.erase(std::remove_if(points.begin(), points.end(), [](const EvaluatedPoint& p) { return !std::isfinite(p.loss); }),
               points.end());
  std::stable_sort(points.begin(), points.end(),
                   [](const EvaluatedPoint& a, const EvaluatedPoint& b) { return a.loss < b.loss; });
  const Eigen::Translation3d to_pivot(pivot_model_mm);
  std::vector<EvaluatedPoint> kept;
  for (const EvaluatedPoint& p : points) {
    if (kept.size() >= n) break;
    const bool distinct = std::all_of(kept.begin(), kept.end(), [&](const EvaluatedPoint& k) {
      const TransformParams d =
          params_from_transform(to_pivot.inverse() * k.T_world_model.inverse() * p.T_world_model * to_pivot);
      return (d.cwiseAbs().array() >= separation.array()).any();
    });
    if (distinct) kept.push_back(p);
  }
  return kept;
}

}  // namespace c3reg
