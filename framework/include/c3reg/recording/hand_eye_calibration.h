// Hand-eye calibration (paper, "Data preprocessing" and "Camera calibration"): the transform X of equation 2 from
// pairs of robot and camera poses, by Park & Martin (1994) as the paper, then refined by least squares over every
// relative motion, with the residuals of both solutions.
//
// Frames (all translations in mm):
//   A_i = T_base_ee      the end-effector pose in the robot's base frame: the matrices of the robot pose log.
//   B_i = T_target_cam   the camera pose in the calibration target's (checkerboard's) frame, camera-to-target. This
//                        is the INVERSE of what OpenCV's solvePnP or calibrateCamera give ([R|t] = T_cam_target,
//                        target points into the camera): B_i = [Rᵀ, -Rᵀt].
//   X   = T_ee_cam       the camera in the end-effector frame (OpenCV's "cam2gripper").
// The target is fixed in the base frame, so B_i = W · A_i · X with W = T_target_base; relative motions then satisfy
// the paper's equation 1, A_a⁻¹A_b·X = X·B_a⁻¹B_b, and equation 2 (c3reg/hand_eye.h) holds with
// W = B_cal·X⁻¹·A_cal⁻¹. The target frame becomes the "world" frame of the registration, in which T_initial places
// the model.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

#include "c3reg/hand_eye.h"

namespace c3reg {

struct HandEyePair {
  Eigen::Isometry3d A = Eigen::Isometry3d::Identity();  // T_base_ee
  Eigen::Isometry3d B = Eigen::Isometry3d::Identity();  // T_target_cam
  int line = 0;                                         // line in the pairs file (0 when not from a file)
};

struct HandEyeOptions {
  // How many mm one radian of rotation error is worth in the refinement's cost. 100 mm/rad makes 1° as costly as
  // 1.75 mm, about the lever arm of a colonoscope tip from the flange.
  double rotation_weight_mm_per_rad = 100;
  // Relative motions rotating less than this have no reliable axis; the degeneracy check ignores them.
  double min_motion_rotation_deg = 1;
  // All motion axes within this angle of one line count as rotation about a single axis (X is then undetermined).
  double min_axis_spread_deg = 2;
};

struct PoseResidual {
  double rotation_deg = 0;
  double translation_mm = 0;
};

struct ResidualStats {
  double mean_deg = 0, rms_deg = 0, max_deg = 0;
  double mean_mm = 0, rms_mm = 0, max_mm = 0;
};
ResidualStats residual_stats(const std::vector<PoseResidual>& residuals);

// AX = XB for one relative motion A_ab = A_a⁻¹A_b, B_ab = B_a⁻¹B_b: the angle of (R_A R_X)(R_X R_B)ᵀ and the
// distance between the translations of A_ab·X and X·B_ab.
PoseResidual motion_residual(const Eigen::Isometry3d& A_ab, const Eigen::Isometry3d& B_ab, const Eigen::Isometry3d& X);
// A predicted pose against a measured one: the angle of R_measuredᵀ R_predicted and the translation distance.
PoseResidual pose_residual(const Eigen::Isometry3d& measured, const Eigen::Isometry3d& predicted);

struct HandEyeSolution {
  HandEye hand_eye;  // X, and A_cal = A_0, B_cal = W·A_0·X (see calibrate_hand_eye)
  Eigen::Isometry3d T_target_base = Eigen::Isometry3d::Identity();  // W = B_cal·X⁻¹·A_cal⁻¹
  std::vector<PoseResidual> motion_residuals;  // AX = XB, one per entry of HandEyeCalibration::motions
  std::vector<PoseResidual> pair_motion_rms;   // per pair i: RMS of the motion residuals of the motions with i
  std::vector<PoseResidual> pose_residuals;    // equation 2's prediction of each B_i against the measured B_i
  ResidualStats motion_stats, pose_stats;
  double cost = 0;  // Σ over motions of ‖rotation residual (rad)·weight‖² + ‖translation residual (mm)‖², in mm²
};

struct HandEyeCalibration {
  std::vector<std::pair<int, int>> motions;  // the relative motions used: every (a, b) with a < b
  HandEyeSolution park_martin, refined;
  int refine_iterations = 0;
};

// Park & Martin (OpenCV's CALIB_HAND_EYE_PARK) for X, then Ceres over X's 6 parameters minimising the weighted AX =
// XB residuals of every motion (a, b), a < b. For each X, W is fitted so that equation 2 predicts every B_i best.
// Errors name `source` (the pairs file): fewer than 3 pairs, or motions that rotate about one axis only (or not at
// all), for which X is not determined.
HandEyeCalibration calibrate_hand_eye(const std::vector<HandEyePair>& pairs, const HandEyeOptions& options,
                                      const std::string& source);

}  // namespace c3reg
