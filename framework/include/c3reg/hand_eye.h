// The hand-eye relation between robot end-effector poses A_i (base frame) and colonoscope camera poses B_i, as
// the paper's equation 2: B_i = B_cal · X⁻¹ · A_cal⁻¹ · A_i · X, with A_cal/B_cal a pose pair kept from the
// calibration and X the hand-eye transform.
#pragma once

#include <Eigen/Geometry>

namespace c3reg {

struct HandEye {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();      // hand-eye transform
  Eigen::Isometry3d A_cal = Eigen::Isometry3d::Identity();  // robot pose retained from the calibration
  Eigen::Isometry3d B_cal = Eigen::Isometry3d::Identity();  // camera pose retained from the calibration
};

// Equation 2: the camera pose B_i for robot pose A_i.
Eigen::Isometry3d camera_pose_from_robot(const HandEye& hand_eye, const Eigen::Isometry3d& A_i);
// Its inverse, A_i = A_cal · X · B_cal⁻¹ · B_i · X⁻¹, for making robot logs from a camera trajectory.
Eigen::Isometry3d robot_pose_from_camera(const HandEye& hand_eye, const Eigen::Isometry3d& B_i);

}  // namespace c3reg
