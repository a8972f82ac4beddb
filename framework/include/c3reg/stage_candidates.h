// Several starts carried from a coarse stage into the next: the best points the stage evaluated that are not
// within one next-stage box of a better one. A coarse loss can be lowest away from the truth (docs/results.md,
// "Why registrations fail"); the finer stage, whose loss is sharper, then chooses among distinct basins instead
// of refining the coarse winner alone.
#pragma once

#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "c3reg/transform.h"

namespace c3reg {

struct EvaluatedPoint {
  Eigen::Isometry3d T_world_model;
  double loss = 0;
};

// Up to n points, lowest loss first. A point is kept only if, for every point kept before it, some parameter of the
// displacement between them (rotation about pivot_model_mm, as the registration parametrizes it) is at least the
// separation's: so no kept point lies inside another's box of ± separation. Non-finite losses are never kept.
std::vector<EvaluatedPoint> distinct_best_points(std::vector<EvaluatedPoint> points, std::size_t n,
                                                 const Eigen::Vector3d& pivot_model_mm,
                                                 const TransformParams& separation);

}  // namespace c3reg
