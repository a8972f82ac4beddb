// Per-pixel camera-frame ray directions, computed once per (camera, mask, scale) and reused by every render:
// the per-candidate hot loop never evaluates the camera model.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "c3reg/camera_model.h"

namespace c3reg {

struct RayTable {
  int width_px = 0, height_px = 0;
  std::vector<Eigen::Vector3f> ray_camera;  // unit directions, row-major, width*height
  std::vector<uint8_t> active;              // 1 = cast this ray (inside the mask and the model's domain)

  std::size_t index(int u, int v) const { return static_cast<std::size_t>(v) * width_px + u; }
};

// mask: empty (all pixels), or CV_8U of the camera's size where non-zero marks the usable image.
RayTable make_ray_table(const CameraModel& camera, const cv::Mat& mask);

// A renderer's check of a table it is given: one ray and one active flag per pixel. Throws Error prefixed with `who`.
void check_ray_table(const RayTable& rays, const std::string& who);

}  // namespace c3reg
