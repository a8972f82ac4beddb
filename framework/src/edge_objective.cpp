// The per-candidate hot loop: render depth, edges, loss, for every keyframe of every candidate.
#include "c3reg/edge_objective.h"

#include <omp.h>

#include <cmath>
#include <limits>

#include "c3reg/error.h"

namespace c3reg {

EdgeObjective::EdgeObjective(const Renderer& renderer, const Loss& loss, const CameraModel& camera,
                             const cv::Mat& scope_mask, const EdgeSettings& edges,
                             const std::vector<Eigen::Isometry3d>& T_world_camera,
                             const std::vector<cv::Mat>& target_depth_mm, const Eigen::Isometry3d& T_center,
                             const TransformParams& half_range, int threads)
    : renderer_(renderer),
      loss_(loss),
      edges_(edges),
      needs_(loss.needs()),
      T_center_(T_center),
      half_range_(half_range),
      threads_(threads > 0 ? threads : omp_get_max_threads()) {
  if (T_world_camera.size() != target_depth_mm.size() || T_world_camera.empty())
    fail("internal error: keyframe poses and target depths differ in number");
  rays_ = make_ray_table(camera, scope_mask);
  cv::Mat mask = scope_mask.empty() ? cv::Mat(camera.height_px(), camera.width_px(), CV_8U, cv::Scalar(255)) : scope_mask;
  valid_ = make_valid_mask(mask, edges.border_erosion_px);
  // Edges are needed to blur them; depth losses read depth straight from the render.
  if (needs_ & kNeedBlurredEdges) needs_ |= kNeedEdges;
  for (std::size_t k = 0; k < T_world_camera.size(); ++k) {
    ObjectiveKeyframe kf;
    kf.T_world_camera = T_world_camera[k];
    if (target_depth_mm[k].cols != camera.width_px() || target_depth_mm[k].rows != camera.height_px())
      fail("internal error: target depth size differs from the camera's at this scale");
    compute_edge_features(target_depth_mm[k], valid_, edges_, needs_ | kNeedDepth, &kf.target);
    // compute_edge_features shares depth's data; own it, the caller's image may go away.
    kf.target.depth_mm = target_depth_mm[k].clone();
    keyframes_.push_back(std::move(kf));
  }
  workspaces_.resize(threads_);
  pivot_model_mm_.setZero();
  for (const auto& B : T_world_camera) pivot_model_mm_ += (T_center_.inverse() * B).translation();
  pivot_model_mm_ /= static_cast<double>(T_world_camera.size());
}

Eigen::Isometry3d EdgeObjective::model_transform(const Eigen::VectorXd& x_unit) const {
  TransformParams delta = x_unit.head<6>().cwiseProduct(half_range_);
  const Eigen::Translation3d to_pivot(pivot_model_mm_);
  return T_center_ * to_pivot * transform_from_params(delta) * to_pivot.inverse();
}

Eigen::VectorXd EdgeObjective::unit_point(const Eigen::Isometry3d& T_world_model) const {
  const Eigen::Translation3d to_pivot(pivot_model_mm_);
  TransformParams delta = params_from_transform(to_pivot.inverse() * T_center_.inverse() * T_world_model * to_pivot);
  return delta.cwiseQuotient(half_range_);
}

double EdgeObjective::keyframe_cost(const Eigen::Isometry3d& T_model_world, std::size_t k, Workspace* ws) const {
  const ObjectiveKeyframe& kf = keyframes_[k];
  renderer_.render(rays_, T_model_world * kf.T_world_camera, kRenderDepth, &ws->render);
  compute_edge_features(ws->render.depth_mm, valid_, edges_, needs_, &ws->features);
  return loss_.cost(ws->features, kf.target);
}

std::vector<double> EdgeObjective::evaluate(const std::vector<Eigen::VectorXd>& xs) const {
  const std::size_t K = keyframes_.size();
  std::vector<Eigen::Isometry3d> T_model_world(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) T_model_world[i] = model_transform(xs[i]).inverse();
  std::vector<double> costs(xs.size() * K, 0.0);
  const long pairs = static_cast<long>(xs.size() * K);
  if (pairs >= 2L * threads_) {
    // One (candidate, keyframe) pair per task: with K = 5 and 100 candidates that is 500 even-sized tasks, which
    // keeps every core busy; the renderer then runs serially inside each task (no nested parallelism).
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads_)
    for (long p = 0; p < pairs; ++p) {
      Workspace& ws = workspaces_[omp_get_thread_num()];
      costs[p] = keyframe_cost(T_model_world[p / K], static_cast<std::size_t>(p % K), &ws);
    }
  } else {
    // Too few pairs to share out (one candidate, few keyframes): let the renderer parallelize over the image.
    for (long p = 0; p < pairs; ++p) costs[p] = keyframe_cost(T_model_world[p / K], static_cast<std::size_t>(p % K), &workspaces_[0]);
  }
  std::vector<double> out(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    double sum = 0;
    for (std::size_t k = 0; k < K; ++k) sum += costs[i * K + k];
    out[i] = std::isfinite(sum) ? sum / static_cast<double>(K) : std::numeric_limits<double>::infinity();
  }
  return out;
}

double EdgeObjective::evaluate_transform(const Eigen::Isometry3d& T_world_model) const {
  return evaluate({unit_point(T_world_model)})[0];
}

void EdgeObjective::render_keyframe(const Eigen::Isometry3d& T_world_model, std::size_t k, RenderResult* render,
                                    KeyframeFeatures* features) const {
  renderer_.render(rays_, T_world_model.inverse() * keyframes_[k].T_world_camera, kRenderDepth | kRenderShading, render);
  compute_edge_features(render->depth_mm, valid_, edges_, needs_ | kNeedEdges | kNeedBlurredEdges, features);
}

}  // namespace c3reg
