// Analytic depth frames for the edge and loss tests: a disc in front of a background, a vertical step, a ramp.
#pragma once

#include <opencv2/core.hpp>

namespace c3reg_test {

// Depth disc_mm inside the disc of radius_px around (cx, cy) (pixel centres at integers), background_mm elsewhere.
inline cv::Mat disc_depth(int width, int height, double cx, double cy, double radius_px, float disc_mm,
                          float background_mm) {
  cv::Mat depth(height, width, CV_32F);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      depth.at<float>(y, x) =
          (x - cx) * (x - cx) + (y - cy) * (y - cy) <= radius_px * radius_px ? disc_mm : background_mm;
  return depth;
}

// left_mm for x < step_x, right_mm from step_x on.
inline cv::Mat step_depth(int width, int height, int step_x, float left_mm, float right_mm) {
  cv::Mat depth(height, width, CV_32F, cv::Scalar(right_mm));
  depth.colRange(0, step_x).setTo(left_mm);
  return depth;
}

// Linear in x from left_mm at x = 0 to right_mm at x = width − 1.
inline cv::Mat ramp_depth(int width, int height, float left_mm, float right_mm) {
  cv::Mat depth(height, width, CV_32F);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) depth.at<float>(y, x) = left_mm + (right_mm - left_mm) * x / (width - 1);
  return depth;
}

inline cv::Mat all_valid(int width, int height) { return cv::Mat(height, width, CV_8U, cv::Scalar(1)); }

}  // namespace c3reg_test
