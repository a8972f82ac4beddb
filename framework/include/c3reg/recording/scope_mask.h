// The scope's mask found from its own video: Olympus frames are black outside a rounded octagon, and C3VD ships
// that region as mask.png (non-zero = image). `c3reg mask` makes the same file for a new recording.
#pragma once

#include <algorithm>
#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "c3reg/run_config.h"

namespace c3reg {

struct ScopeMaskSettings {
  int max_frames = 50;      // frames sampled, spread evenly over the video
  double threshold = 20;    // brightness (0-255) above which a pixel shows image; the border reads a few levels
  int erode_px = 2;         // the border's blur and compression noise: the mask is pulled in by this much
  double rank_fraction = 0.1;  // per pixel, the brightness exceeded by this fraction of the frames (see .cpp)
};

// Accumulates frames one at a time (8-bit colour or grey, all of one size) and keeps, per pixel, the k brightest
// values seen, so memory does not grow with the number of frames.
class ScopeMaskBuilder {
 public:
  explicit ScopeMaskBuilder(ScopeMaskSettings settings, int expected_frames);
  void add_frame(const cv::Mat& frame);
  int frames() const { return frames_; }
  int rank() const { return std::min(k_, std::max(1, frames_)); }  // k: which brightest value the mask thresholds
  // CV_8U 0/255 of the frames' size: threshold, largest connected region, holes inside its outer contour filled,
  // eroded. Error when no frame was added or no pixel exceeds the threshold.
  cv::Mat mask() const;

 private:
  ScopeMaskSettings settings_;
  int k_ = 1, frames_ = 0;
  std::vector<cv::Mat> brightest_;  // brightest_[i]: the (i+1)-th largest brightness per pixel so far
};

// Indices of at most `max_frames` frames spread evenly over [0, num_frames), first and last included.
std::vector<int> spread_frame_indices(int num_frames, int max_frames);

// The sequence's frames through ScopeMaskBuilder. Each frame must be width_px x height_px (the camera's size):
// Error naming the frame file and both sizes otherwise.
cv::Mat scope_mask_of_sequence(const SequenceSettings& sequence, int width_px, int height_px,
                               const ScopeMaskSettings& settings, std::ostream& log);

}  // namespace c3reg
