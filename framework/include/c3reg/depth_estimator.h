// Interface of a depth estimator: turns a keyframe into target depth (mm, camera z-depth).
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "c3reg/component.h"

namespace c3reg {

struct KeyframeInput {
  int frame_index = 0;        // index in the video
  std::string rgb_path;       // the frame's image file, or "VIDEO, frame N" (FrameSource::frame_name): for messages
  cv::Mat rgb;                // CV_8UC3 (BGR, OpenCV's order), already checked against the camera's size
  std::string sequence_dir;   // folder of the sequence config, for estimators that read files beside it
  int width_px = 0, height_px = 0;  // the camera's size
  cv::Mat mask;               // CV_8U of the camera's size, 0 outside the scope's image (empty: no mask)
};

class DepthEstimator : public Component {
 public:
  static constexpr ComponentKind kKind = ComponentKind::DepthEstimator;
  // Returns CV_32F depth in mm of the camera's size (0 = unknown). Throws Error naming the file on bad input.
  virtual cv::Mat estimate(const KeyframeInput& keyframe) const = 0;
};

}  // namespace c3reg
