// The picture `c3reg align` shows while the initial model transform is aligned by hand (the paper: "a custom
// graphical user interface that overlayed the first keyframe with frames rendered at camera pose B_1 as the model
// transform was manually perturbed"): a video frame with the mesh rendered at that frame's camera pose, either as
// the Canny edges of rendered depth (the registration's own features) or as Lambertian shading blended in.
// Headless: the window and keys are the CLI's; this builds images only.
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "c3reg/camera_model.h"
#include "c3reg/depth_estimator.h"
#include "c3reg/feature_domain.h"
#include "c3reg/frame_source.h"
#include "c3reg/mesh.h"
#include "c3reg/pose_log.h"
#include "c3reg/ray_table.h"
#include "c3reg/renderer.h"
#include "c3reg/run_config.h"
#include "c3reg/transform.h"

namespace c3reg {

enum class OverlayMode { Edges, Shading };
OverlayMode overlay_mode_from_name(const std::string& name);  // "edges" | "shading"; Error otherwise
const char* overlay_mode_name(OverlayMode mode);

// Colours (BGR) of the edges mode, as the registration's overlays: rendered magenta, target green, both white.
const cv::Vec3b kRenderedEdgeColour(255, 0, 255);
const cv::Vec3b kTargetEdgeColour(0, 255, 0);
const cv::Vec3b kBothEdgesColour(255, 255, 255);

struct OverlayOptions {
  OverlayMode mode = OverlayMode::Edges;
  double opacity = 0.5;       // shading mode: weight of the render against the frame, in [0, 1]
  bool target_edges = false;  // edges mode: also draw the target depth's edges (runs the depth estimator)
};

struct AlignmentView {
  cv::Mat overlay;         // CV_8UC3 of the frame's (full) size; black outside the scope mask
  cv::Mat rendered_edges;  // CV_8U 0/1 at the preview scale
  cv::Mat target_edges;    // CV_8U 0/1 at the preview scale; empty unless options.target_edges
  cv::Mat valid;           // CV_8U 0/1 at the preview scale: the eroded scope mask the edges are confined to
};

class AlignmentOverlay {
 public:
  // Creates the camera, renderer and depth estimator of `run` from the registry, reads the pose log and mask,
  // loads the mesh and builds its BVH once. Renders run at preview_scale (0 < s <= 1) of the camera's size, with
  // the registration's edge settings in that scale's pixels (as a registration stage at that scale).
  AlignmentOverlay(const RunConfig& run, const Registry& registry, double preview_scale);
  ~AlignmentOverlay();

  int num_frames() const { return num_frames_; }
  const std::vector<int>& keyframes() const { return keyframes_; }  // the registration's keyframes
  int width_px() const { return camera_->width_px(); }             // the frame's size
  int height_px() const { return camera_->height_px(); }
  int preview_width_px() const { return rays_.width_px; }
  int preview_height_px() const { return rays_.height_px; }

  // B_f (world <- camera): the pose log at the frame's time, through equation 2. Error naming the pose log when
  // the log does not cover the frame.
  Eigen::Isometry3d camera_pose(int frame) const;
  // The frame as read (CV_8UC3, full size); the last one read is kept.
  const cv::Mat& frame_rgb(int frame);
  // Renders the mesh at frame f's camera pose with T_initial = transform_from_params(params) (world <- model)
  // and composes the overlay. Error for a frame outside [0, num_frames).
  AlignmentView compose(int frame, const TransformParams& params, const OverlayOptions& options);

 private:
  const cv::Mat& target_edges(int frame);

  RunConfig run_;  // its sequence and edge settings, and what target_image reads
  FeatureDomain domain_;
  std::shared_ptr<const CameraModel> camera_;
  std::shared_ptr<const CameraModel> preview_camera_;
  Mesh mesh_;  // before the renderer, which must not outlive it
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<DepthEstimator> depth_estimator_;
  PoseLog pose_log_;
  std::unique_ptr<FrameSource> frames_;
  int num_frames_ = 0;
  std::vector<int> keyframes_;
  cv::Mat mask_full_, outside_mask_;  // CV_8U 0/255 at full size, and its complement; empty = no mask
  RayTable rays_;      // at the preview scale, inside the scaled mask
  cv::Mat valid_;      // eroded scaled mask, 0/1
  int rgb_frame_ = -1, target_frame_ = -1;
  cv::Mat rgb_, target_edges_;
};

}  // namespace c3reg
