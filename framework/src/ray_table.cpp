// make_ray_table: the camera model evaluated once per pixel, so the renderers' hot loops only read rays.
#include "c3reg/ray_table.h"

#include <omp.h>

#include <string>

#include "c3reg/error.h"
#include "c3reg/parallel_for.h"

namespace c3reg {

RayTable make_ray_table(const CameraModel& camera, const cv::Mat& mask) {
  const int width = camera.width_px(), height = camera.height_px();
  if (!mask.empty() && (mask.cols != width || mask.rows != height))
    throw Error("ray table: mask is " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) +
                " px but the camera is " + std::to_string(width) + "x" + std::to_string(height) + " px");
  if (!mask.empty() && mask.type() != CV_8UC1)
    throw Error("ray table: mask must be a single-channel 8-bit image (CV_8U), got OpenCV type " +
                std::to_string(mask.type()));

  RayTable table;
  table.width_px = width;
  table.height_px = height;
  const std::size_t count = static_cast<std::size_t>(width) * height;
  table.ray_camera.assign(count, Eigen::Vector3f::Zero());
  table.active.assign(count, 0);

  // Rows through parallel_for: the camera is a plugin, and an exception it throws must not leave an OpenMP region.
  parallel_for(height, omp_get_max_threads(), [&](int v) {
    const uint8_t* mask_row = mask.empty() ? nullptr : mask.ptr<uint8_t>(v);
    for (int u = 0; u < width; ++u) {
      if (mask_row && mask_row[u] == 0) continue;
      Eigen::Vector3d ray;
      if (!camera.unproject(Eigen::Vector2d(u, v), &ray)) continue;
      const std::size_t i = table.index(u, v);
      table.ray_camera[i] = ray.cast<float>();
      table.active[i] = 1;
    }
  });
  return table;
}

void check_ray_table(const RayTable& rays, const std::string& who) {
  const std::size_t pixel_count = static_cast<std::size_t>(rays.width_px) * rays.height_px;
  if (rays.ray_camera.size() != pixel_count || rays.active.size() != pixel_count) {
    fail(who + ": ray table of " + std::to_string(rays.width_px) + "x" + std::to_string(rays.height_px) + " px has " +
         std::to_string(rays.ray_camera.size()) + " rays and " + std::to_string(rays.active.size()) + " active flags");
  }
}

}  // namespace c3reg
