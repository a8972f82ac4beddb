// The registration objective of the paper (eq. 7): for a candidate model transform, render depth at every keyframe
// pose, take its blurred Canny edges, and average the loss against the keyframes' target features. The optimizer's
// unit box [-1, 1]^6 maps linearly to ± bounds about a centre transform (the paper's scaling of θ and t).
//
// The rotation of a candidate turns the model about a pivot near what the keyframes see, not about the model's
// origin: a CT mesh's origin can lie hundreds of mm from the colon, and a rotation about it would move the scene
// in front of the camera by more than the translation bounds, coupling the six parameters. The pivot is the
// keyframe cameras' mean position or, closer still, the centroid of the surface they see (RotationPivot).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "c3reg/camera_model.h"
#include "c3reg/edges.h"
#include "c3reg/feature_domain.h"
#include "c3reg/loss.h"
#include "c3reg/ray_table.h"
#include "c3reg/renderer.h"
#include "c3reg/transform.h"

namespace c3reg {

// What a candidate's rotation turns about. KeyframeCameras: the keyframe cameras' mean position. SeenSurface: the
// centroid of the surface the keyframes see at the centre transform, where the edges are; a rotation about it
// moves the seen surface least, so rotation and translation trade off less (about the cameras, a rotation of θ
// also shifts a wall at distance d by d·θ, which a translation mimics).
enum class RotationPivot { KeyframeCameras, SeenSurface };
RotationPivot rotation_pivot_from_name(const std::string& name);  // "cameras" | "seen"; Error otherwise
const char* rotation_pivot_name(RotationPivot pivot);

// What an objective's errors name: a loss or renderer that throws, or a loss that returns NaN or inf (a loss's cost
// must be a finite number), is reported by its plugin name with the video frame of the target it was scoring.
struct ObjectiveLabels {
  std::string renderer = "renderer";
  std::string loss = "loss";
  std::vector<int> frames;  // the video frame of each target; empty = "keyframe k of K"
};

struct ObjectiveKeyframe {
  Eigen::Isometry3d T_world_camera;  // B_k, camera pose from the pose log and hand-eye calibration
  cv::Mat target_image;              // what the target features come from: depth (mm), grey in [0, 1] or an edge map
  KeyframeFeatures target;           // computed once, at this objective's scale
  std::shared_ptr<const LossTarget> prepared;  // the loss's own per-keyframe state (Loss::prepare), may be null
};

class EdgeObjective {
 public:
  // camera: at the working scale; scope_mask: CV_8U at that scale (empty = all); target_images: one CV_32F image
  // per keyframe at that scale, depth in mm (FeatureDomain::Depth), grey intensity in [0, 1] (Colour) or an edge
  // map (Edges; feature_domain.h).
  // T_center is T_world_model at x = 0; half_range is the ± bound of each parameter.
  EdgeObjective(const Renderer& renderer, const Loss& loss, const CameraModel& camera, const cv::Mat& scope_mask,
                const EdgeSettings& edges, const std::vector<Eigen::Isometry3d>& T_world_camera,
                const std::vector<cv::Mat>& target_images, const Eigen::Isometry3d& T_center,
                const TransformParams& half_range, int threads, FeatureDomain domain = FeatureDomain::Depth,
                RotationPivot pivot = RotationPivot::KeyframeCameras, ObjectiveLabels labels = {});

  // T_world_model of a point of the unit box.
  Eigen::Isometry3d model_transform(const Eigen::VectorXd& x_unit) const;
  // The unit-box point of a transform (inverse of model_transform; may lie outside the box).
  Eigen::VectorXd unit_point(const Eigen::Isometry3d& T_world_model) const;
  // Mean loss over the keyframes, for each candidate; the (candidate, keyframe) pairs run in parallel.
  // Not reentrant: it reuses per-thread buffers across calls (the hot loop must not allocate). A plugin's exception
  // or a non-finite cost ends the call with one Error naming the plugin and keyframe, once every thread has stopped.
  std::vector<double> evaluate(const std::vector<Eigen::VectorXd>& xs) const;
  double evaluate_transform(const Eigen::Isometry3d& T_world_model) const;
  // The same loss with the keyframe cameras given per candidate: T_model_camera[i][k] is keyframe k's camera in
  // the model frame for candidate i (a search that also moves the cameras: hand-eye and time-offset refinement).
  std::vector<double> evaluate_camera_poses(const std::vector<std::vector<Eigen::Isometry3d>>& T_model_camera) const;
  // Each (candidate, keyframe) pair's own loss, not averaged: element i·K + k is candidate i at keyframe k (the
  // quality report's test of every frame against small moves of its own camera).
  std::vector<double> keyframe_costs_at_camera_poses(const std::vector<std::vector<Eigen::Isometry3d>>& T_model_camera) const;
  // Each keyframe's loss at a transform (the quality report's per-frame scores); keyframes run in parallel.
  std::vector<double> keyframe_costs(const Eigen::Isometry3d& T_world_model) const;
  // Rendered features of keyframe k at a transform (for overlays and benchmarks).
  void render_keyframe(const Eigen::Isometry3d& T_world_model, std::size_t k, RenderResult* render,
                       KeyframeFeatures* features) const;
  // The same from a camera pose in the model frame.
  void render_camera(const Eigen::Isometry3d& T_model_camera, RenderResult* render, KeyframeFeatures* features) const;
  // Features (the `needs` bits) of a target image of this objective's domain and scale (compute_target_features).
  void target_features(const cv::Mat& image, unsigned needs, KeyframeFeatures* out) const;
  // What the renderer must produce for this domain, and the image of a render the features come from: its depth
  // (depth and edges domains), or (colour) its Lambertian shading lit by a point light at the camera, into *lit.
  unsigned render_outputs() const;
  const cv::Mat& rendered_image(const RenderResult& render, cv::Mat* lit) const;
  FeatureDomain domain() const { return domain_; }
  const Eigen::Isometry3d& center() const { return T_center_; }   // T_world_model at x = 0
  const TransformParams& half_range() const { return half_range_; }
  // The point candidates rotate about, in the model frame at the centre transform (mm).
  const Eigen::Vector3d& pivot_model_mm() const { return pivot_model_mm_; }

  const std::vector<ObjectiveKeyframe>& keyframes() const { return keyframes_; }
  const Loss& loss() const { return loss_; }
  const RayTable& rays() const { return rays_; }
  const cv::Mat& valid() const { return valid_; }

 private:
  struct Workspace {
    RenderResult render;
    cv::Mat lit;  // colour domain: the render's intensity
    KeyframeFeatures features;
  };
  double keyframe_cost(const Eigen::Isometry3d& T_model_camera, std::size_t k, Workspace* ws) const;
  std::string target_text(std::size_t k) const;  // "frame 40", or "keyframe 4 of 5" without frame numbers
  // Every (candidate, keyframe) pair's loss, candidate-major, pose(i, k) giving candidate i's keyframe-k camera
  // in the model frame; mean_costs averages each candidate's over the keyframes.
  template <typename PoseOf>
  std::vector<double> pair_costs(std::size_t candidates, const PoseOf& pose) const;
  template <typename PoseOf>
  std::vector<double> mean_costs(std::size_t candidates, const PoseOf& pose) const;

  const Renderer& renderer_;
  const Loss& loss_;
  EdgeSettings edges_;
  unsigned needs_;         // features of every render
  unsigned target_needs_;  // features of the targets
  RayTable rays_;
  cv::Mat valid_;
  std::vector<ObjectiveKeyframe> keyframes_;
  Eigen::Isometry3d T_center_;
  TransformParams half_range_;
  Eigen::Vector3d pivot_model_mm_;  // see RotationPivot; in the model frame at T_center
  int threads_;
  FeatureDomain domain_;
  ObjectiveLabels labels_;
  std::size_t target_count_;  // K, known before keyframes_ is filled (for errors while preparing the targets)
  cv::Mat light_gain_;  // colour domain: (r_ref · ray z)² per pixel, so lit = shading · gain / z² (see rendered_image)
  mutable std::vector<Workspace> workspaces_;  // one per thread
};

}  // namespace c3reg
