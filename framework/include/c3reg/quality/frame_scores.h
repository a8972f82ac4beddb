// An alignment score for every frame of the video, not only the keyframes: the registration's loss between the
// frame's target (depth from the depth estimator, or the grey frame) and the mesh rendered at the frame's camera
// pose under the registered transform. A frame whose score stands far above the others is one whose ground truth
// should not be trusted (the pose log drifts there, or the target depth is wrong).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "c3reg/camera_model.h"
#include "c3reg/edges.h"
#include "c3reg/edge_objective.h"
#include "c3reg/loss.h"
#include "c3reg/renderer.h"

namespace c3reg {

struct FrameScores {
  std::vector<int> frames;
  std::vector<double> loss;
  std::vector<bool> is_keyframe;
  std::vector<bool> suspect;     // loss above median + 5·(1.4826·MAD), and above every keyframe's
  double median = 0, mad = 0, keyframe_max = 0;
  double scale = 0;
  int suspect_count() const;
};

// target_image(f): the frame's target image at full camera size (as the registration makes it).
FrameScores score_frames(const Renderer& renderer, const Loss& loss, const std::shared_ptr<const CameraModel>& camera,
                         const cv::Mat& scope_mask,
                         const EdgeSettings& edges, FeatureDomain domain, double scale, const std::vector<int>& frames,
                         const std::vector<int>& keyframes, const std::vector<Eigen::Isometry3d>& T_world_camera,
                         const std::function<cv::Mat(int)>& target_image, const Eigen::Isometry3d& T_world_model,
                         int threads, const ObjectiveLabels& labels = {});

std::string frame_scores_csv(const FrameScores& scores);
cv::Mat frame_scores_chart(const FrameScores& scores, const std::string& loss_name);

}  // namespace c3reg
