// What a registration reads before its first render (components, keyframe poses, target images, the mesh in the
// renderer) and the objective of each coarse-to-fine stage made from it. `register` and `landscape` share these,
// so that a landscape shows exactly the loss the optimizer sees.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "c3reg/camera_model.h"
#include "c3reg/depth_estimator.h"
#include "c3reg/edge_objective.h"
#include "c3reg/frame_source.h"
#include "c3reg/loss.h"
#include "c3reg/mesh.h"
#include "c3reg/pose_log.h"
#include "c3reg/quality/uncertainty.h"
#include "c3reg/renderer.h"
#include "c3reg/run_config.h"

namespace c3reg {

struct RegistrationInputs {
  std::unique_ptr<Mesh> mesh;  // before the renderer: the renderer may share the mesh's buffers
  std::shared_ptr<const CameraModel> camera;  // at full resolution
  std::unique_ptr<Renderer> renderer;         // with the mesh set
  std::unique_ptr<Loss> loss;
  std::unique_ptr<Loss> frame_loss;  // quality.frame_loss when it is another loss than the registration's; else null
  EdgeErrorChoice edge_error;        // the uncertainty's resolution term: quality.edge_error_px or the loss's own
  std::unique_ptr<DepthEstimator> depth_estimator;
  std::unique_ptr<PoseLog> pose_log;
  std::unique_ptr<FrameSource> frames;  // checked against the camera's size
  FeatureDomain domain = FeatureDomain::Depth;
  int num_frames = 0;
  std::vector<int> keyframes;
  std::vector<Eigen::Isometry3d> T_world_camera;  // B_k of each keyframe
  cv::Mat mask;                                  // full resolution; empty = none
  std::vector<cv::Mat> rgb;                      // each keyframe's video frame (BGR)
  std::vector<cv::Mat> target_images;            // depth (mm), linear grey in [0, 1] or a 0/1 edge map, per keyframe
  double mesh_load_s = 0;                        // loading the mesh and building the BVH
};

// Reads and checks every input (files, sizes, pose-log coverage); Error naming what is wrong.
RegistrationInputs load_registration_inputs(const RunConfig& run, const Registry& registry);

// A frame's target image at full camera size, checked as the keyframes' are: the depth estimator's depth (mm),
// (colour domain) the grey frame, linear in [0, 1], or (edges domain) its edge image as a 0/1 map (read_edge_map).
// *rgb (if given) receives the frame.
cv::Mat frame_target_image(const RunConfig& run, const RegistrationInputs& inputs, int frame, cv::Mat* rgb = nullptr);
// The same for jobs without RegistrationInputs (c3reg align).
// mask: the scope mask at full size (load_sequence_mask; empty = none), handed to the depth estimator.
cv::Mat frame_target_image(const RunConfig& run, const CameraModel& camera, const DepthEstimator& estimator,
                           FeatureDomain domain, FrameSource& frames, const cv::Mat& mask, int frame,
                           cv::Mat* rgb = nullptr);
// The target image of a frame already read (as frame_target_image makes it from `frames`).
cv::Mat target_image(const RunConfig& run, const DepthEstimator& estimator, FeatureDomain domain,
                     const KeyframeInput& keyframe);
// What a depth estimator is given for frame `frame`: the frame from `frames` (or `rgb`, when the caller has read
// it already), its name, the camera's size, the mask.
KeyframeInput keyframe_input(const SequenceSettings& sequence, const CameraModel& camera, FrameSource& frames,
                             const cv::Mat& mask, int frame, const cv::Mat& rgb = cv::Mat());

// The camera of stage `stage` (0-based): the full camera scaled by registration.scales[stage].
std::shared_ptr<const CameraModel> stage_camera(const RunConfig& run, const RegistrationInputs& inputs, std::size_t stage);

// The ± bounds of stage `stage` (0-based): the config's bounds, times stage_shrink once per earlier stage.
TransformParams stage_half_range(const RegistrationSettings& settings, std::size_t stage);

// What the run's objectives name in their errors: its renderer and loss plugins, and the video frame of each target
// (empty: "keyframe k of K").
ObjectiveLabels objective_labels(const RunConfig& run, std::vector<int> frames = {});

// The objective of stage `stage` at its scale (camera, mask and target images resampled), its unit box spanning
// ± half_range about T_center.
std::unique_ptr<EdgeObjective> make_stage_objective(const RunConfig& run, const RegistrationInputs& inputs,
                                                    std::size_t stage, const Eigen::Isometry3d& T_center,
                                                    const TransformParams& half_range);
// The same for any camera (at its scale), keyframe poses and full-size target images of the video frames `frames`
// (what its errors name): the camera refinement's own keyframes, spread over the whole video.
std::unique_ptr<EdgeObjective> make_objective_at(const RunConfig& run, const RegistrationInputs& inputs,
                                                 const CameraModel& camera,
                                                 const std::vector<Eigen::Isometry3d>& T_world_camera,
                                                 const std::vector<cv::Mat>& target_images,
                                                 const std::vector<int>& frames, const Eigen::Isometry3d& T_center,
                                                 const TransformParams& half_range);

}  // namespace c3reg
