// The hand-eye relation (paper, equation 2): a hand-computed case and the robot <-> camera round trip.
#include <catch2/catch.hpp>

#include "c3reg/hand_eye.h"

namespace {

Eigen::Isometry3d random_pose() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d::Random() * 50;
  return T;
}

}  // namespace

TEST_CASE("hand-eye: equation 2 on a hand-computed case", "[hand_eye]") {
  // Camera 10 mm along the tool's x axis, A_cal = I, B_cal = 5 mm along z; the robot turns 90° about its z.
  // B = B_cal·X⁻¹·A·X maps p to Rz(90°)(p + 10x) - 10x + 5z, i.e. Rz(90°) and translation (-10, 10, 5).
  c3reg::HandEye h;
  h.X = Eigen::Translation3d(10, 0, 0);
  h.B_cal = Eigen::Translation3d(0, 0, 5);
  const Eigen::Isometry3d A(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Isometry3d B = c3reg::camera_pose_from_robot(h, A);
  CHECK(B.linear().isApprox(A.linear()));
  CHECK(B.translation().isApprox(Eigen::Vector3d(-10, 10, 5)));
}

TEST_CASE("hand-eye: the calibration pair maps onto itself, and robot <-> camera round-trips", "[hand_eye]") {
  c3reg::HandEye h;
  h.X = random_pose();
  h.A_cal = random_pose();
  h.B_cal = random_pose();
  CHECK(c3reg::camera_pose_from_robot(h, h.A_cal).isApprox(h.B_cal, 1e-12));
  for (int i = 0; i < 5; ++i) {
    const Eigen::Isometry3d A = random_pose();
    CHECK(c3reg::robot_pose_from_camera(h, c3reg::camera_pose_from_robot(h, A)).isApprox(A, 1e-12));
    const Eigen::Isometry3d B = random_pose();
    CHECK(c3reg::camera_pose_from_robot(h, c3reg::robot_pose_from_camera(h, B)).isApprox(B, 1e-12));
  }
}
