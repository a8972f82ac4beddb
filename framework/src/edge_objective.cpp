// The per-candidate hot loop: render depth, edges, loss, for every keyframe of every candidate.
#include "c3reg/edge_objective.h"

#include <omp.h>

#include <cmath>
#include <exception>
#include <utility>

#include "c3reg/error.h"
#include "c3reg/parallel_for.h"

namespace c3reg {

namespace {

// Runs a plugin's call; anything it throws becomes one Error naming the plugin and what it was doing ("scoring
// frame 40"). Nothing is formatted unless it throws (target() makes the target's words): this runs for every
// candidate.
template <class Call, class Target>
auto call_plugin(const char* kind, const std::string& name, const char* doing, const Target& target, Call call)
    -> decltype(call()) {
  try {
    return call();
  } catch (const std::exception& e) {
    fail(std::string(kind) + " '" + name + "' failed " + doing + " " + target() + ": " + e.what());
  } catch (...) {
    fail(std::string(kind) + " '" + name + "' failed " + doing + " " + target() +
         " with an exception that is not a std::exception");
  }
}

}  // namespace

EdgeObjective::EdgeObjective(const Renderer& renderer, const Loss& loss, const CameraModel& camera,
                             const cv::Mat& scope_mask, const EdgeSettings& edges,
                             const std::vector<Eigen::Isometry3d>& T_world_camera,
                             const std::vector<cv::Mat>& target_images, const Eigen::Isometry3d& T_center,
                             const TransformParams& half_range, int threads, FeatureDomain domain,
                             RotationPivot pivot, ObjectiveLabels labels)
    : renderer_(renderer),
      loss_(loss),
      edges_(edges),
      needs_(loss.needs()),
      target_needs_(loss.target_needs()),
      T_center_(T_center),
      half_range_(half_range),
      threads_(threads > 0 ? threads : omp_get_max_threads()),
      domain_(domain),
      labels_(std::move(labels)),
      target_count_(T_world_camera.size()) {
  if (T_world_camera.size() != target_images.size() || T_world_camera.empty())
    fail("internal error: keyframe poses and target images differ in number");
  if (!labels_.frames.empty() && labels_.frames.size() != T_world_camera.size())
    fail("internal error: the objective's frame numbers differ in number from its targets");
  if (!target_has_depth(domain_) && ((needs_ | target_needs_) & kNeedDepth))
    fail("loss '" + labels_.loss + "' compares depth, which the " + feature_domain_name(domain_) +
         " domain's targets do not have; use an edge loss (e.g. --set loss=edge_product)");
  rays_ = make_ray_table(camera, scope_mask);
  if (domain_ == FeatureDomain::Colour) {
    // The scope's light sits at the lens, so a frame darkens with the square of the distance along the ray; that
    // falloff is what makes a fold's far side dark behind its rim. r_ref only sets where the log is clamped, and a
    // global gain is an offset in the log. Rays at or beyond 90° from the axis (gain 0) give no light.
    constexpr float kReferenceRangeMm = 20.f;
    light_gain_.create(rays_.height_px, rays_.width_px, CV_32F);
    for (int v = 0; v < rays_.height_px; ++v)
      for (int u = 0; u < rays_.width_px; ++u) {
        const float ray_z = rays_.ray_camera[rays_.index(u, v)].z();
        light_gain_.at<float>(v, u) = ray_z > 0 ? (kReferenceRangeMm * ray_z) * (kReferenceRangeMm * ray_z) : 0.f;
      }
  }
  cv::Mat mask = scope_mask.empty() ? cv::Mat(camera.height_px(), camera.width_px(), CV_8U, cv::Scalar(255)) : scope_mask;
  valid_ = make_valid_mask(mask, edges.border_erosion_px);
  // Edges are needed to blur them; depth losses read depth straight from the render.
  if (needs_ & kNeedBlurredEdges) needs_ |= kNeedEdges;
  if (target_needs_ & kNeedBlurredEdges) target_needs_ |= kNeedEdges;
  for (std::size_t k = 0; k < T_world_camera.size(); ++k) {
    ObjectiveKeyframe kf;
    kf.T_world_camera = T_world_camera[k];
    if (target_images[k].cols != camera.width_px() || target_images[k].rows != camera.height_px() ||
        target_images[k].type() != CV_32F)
      fail("internal error: a target image is not CV_32F of the camera's size at this scale");
    // Own the image: the features share its data, and the caller's image may go away.
    kf.target_image = target_images[k].clone();
    target_features(kf.target_image, target_needs_, &kf.target);
    kf.prepared = call_plugin("loss", labels_.loss, "preparing the target of", [&] { return target_text(k); },
                              [&] { return loss_.prepare(kf.target); });
    keyframes_.push_back(std::move(kf));
  }
  workspaces_.resize(threads_);
  pivot_model_mm_.setZero();
  for (const auto& B : T_world_camera) pivot_model_mm_ += (T_center_.inverse() * B).translation();
  pivot_model_mm_ /= static_cast<double>(T_world_camera.size());
  if (pivot == RotationPivot::SeenSurface) {
    // K renders at the centre, once per objective: nothing next to the thousands of candidates it scores. A centre
    // that sees no surface at all keeps the cameras' pivot (the search then has nothing to align anyway).
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    long hits = 0;
    RenderResult render;
    for (const auto& kf : keyframes_) {
      renderer_.render(rays_, T_center_.inverse() * kf.T_world_camera, kRenderDepth | kRenderHitPoint, &render);
      for (int v = 0; v < render.depth_mm.rows; ++v)
        for (int u = 0; u < render.depth_mm.cols; ++u)
          if (render.depth_mm.at<float>(v, u) > 0 && valid_.at<uint8_t>(v, u)) {
            const cv::Vec3f& p = render.hit_point_model.at<cv::Vec3f>(v, u);
            sum += Eigen::Vector3d(p[0], p[1], p[2]);
            ++hits;
          }
    }
    if (hits > 0) pivot_model_mm_ = sum / static_cast<double>(hits);
  }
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

std::string EdgeObjective::target_text(std::size_t k) const {
  if (!labels_.frames.empty()) return "frame " + std::to_string(labels_.frames[k]);
  return "keyframe " + std::to_string(k + 1) + " of " + std::to_string(target_count_);
}

double EdgeObjective::keyframe_cost(const Eigen::Isometry3d& T_model_camera, std::size_t k, Workspace* ws) const {
  const auto target = [&] { return target_text(k); };
  call_plugin("renderer", labels_.renderer, "rendering", target,
              [&] { renderer_.render(rays_, T_model_camera, render_outputs(), &ws->render); });
  compute_render_features(domain_, rendered_image(ws->render, &ws->lit), valid_, edges_, needs_, &ws->features);
  const double cost = call_plugin("loss", labels_.loss, "scoring", target, [&] {
    return loss_.cost(ws->features, keyframes_[k].target, keyframes_[k].prepared.get());
  });
  // A NaN would be neither better nor worse than anything, and an optimizer would quietly skip or resample it.
  if (!std::isfinite(cost))
    fail("loss '" + labels_.loss + "' returned " + (std::isnan(cost) ? "NaN" : "an infinite cost") + " scoring " +
         target() + ": a loss's cost must be a finite number");
  return cost;
}

template <typename PoseOf>
std::vector<double> EdgeObjective::pair_costs(std::size_t candidates, const PoseOf& pose) const {
  const std::size_t K = keyframes_.size();
  std::vector<double> costs(candidates * K, 0.0);
  const long pairs = static_cast<long>(candidates * K);
  if (pairs >= 2L * threads_) {
    // One (candidate, keyframe) pair per task: with K = 5 and 100 candidates that is 500 even-sized tasks, which
    // keeps every core busy; the renderer then runs serially inside each task (no nested parallelism). parallel_for
    // carries the first exception out of the region: one leaving an OpenMP region would end the process.
    parallel_for(static_cast<int>(pairs), threads_, [&](int p) {
      const std::size_t i = static_cast<std::size_t>(p) / K, k = static_cast<std::size_t>(p) % K;
      costs[p] = keyframe_cost(pose(i, k), k, &workspaces_[omp_get_thread_num()]);
    });
  } else {
    // Too few pairs to share out (one candidate, few keyframes): let the renderer parallelize over the image.
    for (long p = 0; p < pairs; ++p) {
      const std::size_t i = static_cast<std::size_t>(p) / K, k = static_cast<std::size_t>(p) % K;
      costs[p] = keyframe_cost(pose(i, k), k, &workspaces_[0]);
    }
  }
  return costs;  // finite: keyframe_cost refuses a non-finite cost
}

template <typename PoseOf>
std::vector<double> EdgeObjective::mean_costs(std::size_t candidates, const PoseOf& pose) const {
  const std::size_t K = keyframes_.size();
  const std::vector<double> costs = pair_costs(candidates, pose);
  std::vector<double> out(candidates);
  for (std::size_t i = 0; i < candidates; ++i) {
    double sum = 0;
    for (std::size_t k = 0; k < K; ++k) sum += costs[i * K + k];
    out[i] = sum / static_cast<double>(K);
  }
  return out;
}

std::vector<double> EdgeObjective::evaluate(const std::vector<Eigen::VectorXd>& xs) const {
  std::vector<Eigen::Isometry3d> T_model_world(xs.size());
  for (std::size_t i = 0; i < xs.size(); ++i) T_model_world[i] = model_transform(xs[i]).inverse();
  return mean_costs(xs.size(), [&](std::size_t i, std::size_t k) {
    return T_model_world[i] * keyframes_[k].T_world_camera;
  });
}

std::vector<double> EdgeObjective::evaluate_camera_poses(
    const std::vector<std::vector<Eigen::Isometry3d>>& T_model_camera) const {
  for (const auto& poses : T_model_camera)
    if (poses.size() != keyframes_.size()) fail("internal error: a candidate's camera poses differ in number from the keyframes");
  return mean_costs(T_model_camera.size(), [&](std::size_t i, std::size_t k) { return T_model_camera[i][k]; });
}

std::vector<double> EdgeObjective::keyframe_costs_at_camera_poses(
    const std::vector<std::vector<Eigen::Isometry3d>>& T_model_camera) const {
  for (const auto& poses : T_model_camera)
    if (poses.size() != keyframes_.size()) fail("internal error: a candidate's camera poses differ in number from the keyframes");
  return pair_costs(T_model_camera.size(), [&](std::size_t i, std::size_t k) { return T_model_camera[i][k]; });
}

double EdgeObjective::evaluate_transform(const Eigen::Isometry3d& T_world_model) const {
  return evaluate({unit_point(T_world_model)})[0];
}

std::vector<double> EdgeObjective::keyframe_costs(const Eigen::Isometry3d& T_world_model) const {
  const Eigen::Isometry3d T_model_world = T_world_model.inverse();
  std::vector<double> costs(keyframes_.size());
  parallel_for(static_cast<int>(keyframes_.size()), threads_, [&](int k) {
    costs[k] = keyframe_cost(T_model_world * keyframes_[k].T_world_camera, static_cast<std::size_t>(k),
                             &workspaces_[omp_get_thread_num()]);
  });
  return costs;
}

void EdgeObjective::render_keyframe(const Eigen::Isometry3d& T_world_model, std::size_t k, RenderResult* render,
                                    KeyframeFeatures* features) const {
  render_camera(T_world_model.inverse() * keyframes_[k].T_world_camera, render, features);
}

void EdgeObjective::render_camera(const Eigen::Isometry3d& T_model_camera, RenderResult* render,
                                  KeyframeFeatures* features) const {
  renderer_.render(rays_, T_model_camera, kRenderDepth | kRenderShading, render);
  cv::Mat lit;
  compute_render_features(domain_, rendered_image(*render, &lit), valid_, edges_,
                          needs_ | target_needs_ | kNeedEdges | kNeedBlurredEdges, features);
}

void EdgeObjective::target_features(const cv::Mat& image, unsigned needs, KeyframeFeatures* out) const {
  compute_target_features(domain_, image, valid_, edges_, needs, out);
}

unsigned EdgeObjective::render_outputs() const {
  return domain_ == FeatureDomain::Colour ? kRenderDepth | kRenderShading : kRenderDepth;
}

const cv::Mat& EdgeObjective::rendered_image(const RenderResult& render, cv::Mat* lit) const {
  if (domain_ != FeatureDomain::Colour) return render.depth_mm;
  // lit = shading · (r_ref / range)², range = z / ray z: the per-pixel part is light_gain_, made once.
  lit->create(render.shading.size(), CV_32F);
  for (int v = 0; v < lit->rows; ++v) {
    const float* z = render.depth_mm.ptr<float>(v);
    const float* shade = render.shading.ptr<float>(v);
    const float* gain = light_gain_.ptr<float>(v);
    float* out = lit->ptr<float>(v);
    for (int u = 0; u < lit->cols; ++u) out[u] = z[u] > 0 && gain[u] > 0 ? shade[u] * gain[u] / (z[u] * z[u]) : 0.f;
  }
  return *lit;
}

RotationPivot rotation_pivot_from_name(const std::string& name) {
  if (name == "cameras") return RotationPivot::KeyframeCameras;
  if (name == "seen") return RotationPivot::SeenSurface;
  fail("unknown rotation pivot '" + name + "': expected cameras or seen");
}

const char* rotation_pivot_name(RotationPivot pivot) {
  return pivot == RotationPivot::KeyframeCameras ? "cameras" : "seen";
}

}  // namespace c3reg
