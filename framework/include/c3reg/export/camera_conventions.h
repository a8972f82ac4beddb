// The pose and pixel conventions of the training tools c3reg exports to, against c3reg's own. c3reg: a pose is
// T_world_camera (camera to world, mm), camera axes x right, y down, z forward, and pixel (0, 0) is the centre of the
// top-left pixel. COLMAP stores world-to-camera (a unit quaternion, w first, and a translation) with the same axes,
// and puts the top-left pixel's centre at (0.5, 0.5). nerfstudio stores camera-to-world with OpenGL's axes (x right,
// y up, z backward) and generates a pixel's ray at index + 0.5, so its principal point is COLMAP's too.
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "c3reg/recording/undistort.h"

namespace c3reg {

// COLMAP's images.txt pose of a camera: X_camera = R(q) X_world + t. q has w >= 0 (q and -q are one rotation).
struct ColmapPose {
  Eigen::Quaterniond q_camera_world;
  Eigen::Vector3d t_camera_world = Eigen::Vector3d::Zero();
};
ColmapPose colmap_pose(const Eigen::Isometry3d& T_world_camera);

// PINHOLE's parameters fx, fy, cx, cy in COLMAP's (and nerfstudio's) pixel convention: c3reg's centre + 0.5.
std::array<double, 4> colmap_pinhole_params(const PinholeIntrinsics& pinhole);

// nerfstudio's transform_matrix: camera-to-world with the camera's y and z axes flipped, the translation in metres.
Eigen::Matrix4d nerfstudio_transform_matrix(const Eigen::Isometry3d& T_world_camera_mm);

}  // namespace c3reg
