// Flow by reprojection: each current pixel's surface point is moved into the previous camera and projected.
#include "c3reg/gt/optical_flow.h"

#include <omp.h>

#include <cmath>
#include <limits>

#include "c3reg/error.h"
#include "c3reg/parallel_for.h"

namespace c3reg::gt {

namespace {

bool visible_in_previous(const cv::Mat& depth_previous_mm, const Eigen::Vector2d& pixel, double z_mm,
                         const FlowVisibility& visibility) {
  const int u0 = static_cast<int>(std::floor(pixel.x())), v0 = static_cast<int>(std::floor(pixel.y()));
  const double tolerance = visibility.tolerance_mm + visibility.tolerance_fraction * std::abs(z_mm);
  for (int dv = 0; dv <= 1; ++dv)
    for (int du = 0; du <= 1; ++du) {
      const int u = u0 + du, v = v0 + dv;
      if (u < 0 || v < 0 || u >= depth_previous_mm.cols || v >= depth_previous_mm.rows) continue;
      const float z_seen = depth_previous_mm.at<float>(v, u);
      if (z_seen != 0.f && std::abs(z_seen - z_mm) <= tolerance) return true;
    }
  return false;
}

}  // namespace

cv::Mat optical_flow_to_previous(const CameraModel& camera, const RayTable& rays, const cv::Mat& depth_current_mm,
                                 const Eigen::Isometry3d& T_previous_current, const cv::Mat& depth_previous_mm,
                                 const FlowVisibility& visibility) {
  const int W = rays.width_px, H = rays.height_px;
  for (const cv::Mat* m : {&depth_current_mm, &depth_previous_mm})
    if (m->type() != CV_32F || m->cols != W || m->rows != H)
      fail("optical flow: depth renders must be CV_32F " + std::to_string(W) + "x" + std::to_string(H) +
           " (the ray table's size)");
  const float no_value = std::numeric_limits<float>::quiet_NaN();
  cv::Mat flow(H, W, CV_32FC2, cv::Scalar(no_value, no_value));
  const Eigen::Matrix3d R = T_previous_current.linear();
  const Eigen::Vector3d t = T_previous_current.translation();
  // Rows through parallel_for: the camera is a plugin, and an exception it throws must not leave an OpenMP region.
  parallel_for(H, omp_get_max_threads(), [&](int v) {
    for (int u = 0; u < W; ++u) {
      const float z = depth_current_mm.at<float>(v, u);
      const Eigen::Vector3f& ray = rays.ray_camera[rays.index(u, v)];
      if (z == 0.f || ray.z() == 0.f) continue;
      // The hit point is ray · (z / ray.z): exact for any ray length, also past 90° off axis where z < 0.
      const Eigen::Vector3d P_current = ray.cast<double>() * (static_cast<double>(z) / ray.z());
      const Eigen::Vector3d P_previous = R * P_current + t;
      Eigen::Vector2d pixel;
      if (!camera.project(P_previous, &pixel)) continue;
      if (!(pixel.x() > -0.5 && pixel.y() > -0.5 && pixel.x() < W - 0.5 && pixel.y() < H - 0.5)) continue;
      if (!visible_in_previous(depth_previous_mm, pixel, P_previous.z(), visibility)) continue;
      flow.at<cv::Vec2f>(v, u) = cv::Vec2f(static_cast<float>(pixel.x() - u), static_cast<float>(pixel.y() - v));
    }
  });
  return flow;
}

}  // namespace c3reg::gt
