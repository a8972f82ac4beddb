// c3reg's poses and pixels in COLMAP's and nerfstudio's conventions (see the header for each convention).
#include "c3reg/export/camera_conventions.h"

namespace c3reg {

ColmapPose colmap_pose(const Eigen::Isometry3d& T_world_camera) {
  const Eigen::Isometry3d T_camera_world = T_world_camera.inverse();
  ColmapPose out;
  out.q_camera_world = Eigen::Quaterniond(T_camera_world.linear()).normalized();
  if (out.q_camera_world.w() < 0) out.q_camera_world.coeffs() *= -1;
  out.t_camera_world = T_camera_world.translation();
  return out;
}

std::array<double, 4> colmap_pinhole_params(const PinholeIntrinsics& pinhole) {
  return {pinhole.fx, pinhole.fy, pinhole.cx + 0.5, pinhole.cy + 0.5};
}

Eigen::Matrix4d nerfstudio_transform_matrix(const Eigen::Isometry3d& T_world_camera_mm) {
  Eigen::Matrix4d m = T_world_camera_mm.matrix();
  m.col(1) *= -1;  // the camera's y axis: down (c3reg, OpenCV) -> up (OpenGL)
  m.col(2) *= -1;  // z: forward -> backward; the camera looks along -z
  m.block<3, 1>(0, 3) /= 1000.0;  // mm -> m, nerfstudio's unit (its depth_unit_scale_factor converts to metres)
  return m;
}

}  // namespace c3reg
