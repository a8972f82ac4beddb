// Depth estimator `onnx`: a depth network run in-process through OpenCV DNN, no Python at run time. The frame is
// resized to the network's input, normalized, run, and the single-channel output is turned into depth in mm at the
// camera's size, with the scope mask applied (0 = unknown outside it).
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include <opencv2/dnn.hpp>

#include "c3reg/depth_estimator.h"

namespace c3reg {

struct OnnxDepthSettings {
  std::string model;                    // .onnx file; relative to the sequence config's folder unless absolute
  int input_width_px = 320, input_height_px = 256;  // what the network is run on (the frame is resized to it)
  // How the frame's RGB becomes the network's input: "unit" (RGB / 255, in [0, 1]) or "imagenet" (then minus
  // ImageNet's mean, over its standard deviation, per channel: what Depth Anything and most backbones expect).
  std::string normalize = "unit";
  // What the output means: "depth" (depth = output x output_scale_mm) or "inverse_relative" (a relative inverse
  // depth, as Depth Anything V2 gives: depth = output_scale_mm / output; its unknown scale does not move edges of
  // log depth, but a shift in it, which this cannot recover, bends them).
  std::string output = "depth";
  double output_scale_mm = 100;
};

class OnnxDepth final : public DepthEstimator {
 public:
  explicit OnnxDepth(OnnxDepthSettings settings);  // checks the settings; the model is read (and required) on first use
  cv::Mat estimate(const KeyframeInput& keyframe) const override;

  // The model file a keyframe of this sequence uses (for messages and tests).
  std::string model_path(const KeyframeInput& keyframe) const;

 private:
  // Reads the model and runs it once on a blank input to check what it takes and gives (Error naming the file).
  void load(const std::string& path) const;
  cv::Mat input_blob(const cv::Mat& bgr) const;

  OnnxDepthSettings s_;
  // The network is loaded once, on the first keyframe (a relative path needs the sequence's folder), and
  // cv::dnn::Net::forward is not const: one forward at a time.
  mutable std::mutex mutex_;
  mutable std::unique_ptr<cv::dnn::Net> net_;
  mutable std::string loaded_path_;
};

}  // namespace c3reg
