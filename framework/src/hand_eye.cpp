// Robot <-> camera poses through the hand-eye calibration (paper, equation 2).
#include "c3reg/hand_eye.h"

namespace c3reg {

Eigen::Isometry3d camera_pose_from_robot(const HandEye& h, const Eigen::Isometry3d& A_i) {
  return h.B_cal * h.X.inverse() * h.A_cal.inverse() * A_i * h.X;
}

Eigen::Isometry3d robot_pose_from_camera(const HandEye& h, const Eigen::Isometry3d& B_i) {
  return h.A_cal * h.X * h.B_cal.inverse() * B_i * h.X.inverse();
}

}  // namespace c3reg
