// Depth estimator `files`: the target depth of keyframe i is read from a folder of predicted depth frames (the
// authors' `depth/0000.png ...`, 16-bit, 65535 = scale_mm), e.g. written beforehand by a GAN.
#pragma once

#include <string>

#include "c3reg/depth_estimator.h"

namespace c3reg {

class FilesDepth final : public DepthEstimator {
 public:
  // folder: relative to the keyframe's sequence_dir unless absolute. pattern: printf pattern with exactly one
  // integer conversion (%d, %04d, %i), applied to the frame index; anything else is refused here (Error), since
  // a stray %s would be undefined behaviour in snprintf. scale_mm: depth of code 65535 (> 0).
  FilesDepth(std::string folder, std::string pattern, double scale_mm);

  cv::Mat estimate(const KeyframeInput& keyframe) const override;

  // The file read for a keyframe (for messages and tests).
  std::string frame_path(const KeyframeInput& keyframe) const;

 private:
  std::string folder_, pattern_;
  double scale_mm_;
};

}  // namespace c3reg
