// The pose pairs file of `c3reg calibrate handeye`, and synthetic pairs with a known X for tests and trials.
//
// Format: one pair a line, 32 numbers separated by commas or whitespace: first A = T_base_ee (the robot pose, as in
// the pose log), then B = T_target_cam (the camera pose in the checkerboard's frame, camera-to-target), each as its
// 16 entries of the homogeneous 4x4 in COLUMN-major order (values 13-15 of each are the translation, mm). Blank lines
// and lines starting with '#' are skipped. From OpenCV's solvePnP (rvec, tvec give T_cam_target = [R|t]), write
// B = [Rᵀ | -Rᵀ·tvec], the inverse. Frames and equations: c3reg/recording/hand_eye_calibration.h.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "c3reg/recording/hand_eye_calibration.h"

namespace c3reg {

// Throws Error "FILE:LINE: ..." for a line without 32 values, a non-number or a non-rigid matrix (naming A or B),
// "FILE: ..." when the file cannot be read. An empty file gives no pairs (calibrate_hand_eye refuses it).
std::vector<HandEyePair> read_hand_eye_pairs(const std::string& path);
// The same format (%.17g), written atomically; `comment` lines (without '#') come first.
void write_hand_eye_pairs(const std::string& path, const std::vector<HandEyePair>& pairs,
                          const std::vector<std::string>& comment);

struct HandEyeSynthSettings {
  int count = 15;
  uint64_t seed = 1;
  double rotation_range_deg = 30;   // each pose turns up to ± this about each end-effector axis
  double translation_range_mm = 50;  // and moves up to ± this along each base axis
  double noise_rotation_deg = 0;     // Gaussian σ of each angle-axis component of the error added to B (camera frame)
  double noise_translation_mm = 0;   // Gaussian σ of each component of B's translation error
};

struct HandEyeSynth {
  std::vector<HandEyePair> pairs;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();              // the true T_ee_cam
  Eigen::Isometry3d T_target_base = Eigen::Isometry3d::Identity();  // the true W
};

// Seeded: X (any rotation, translation up to 100 mm per axis) and W (target up to 500 mm from the base) are drawn
// from the seed, robot poses scatter about a working pose, and B_i = W·A_i·X plus the noise.
HandEyeSynth synthesize_hand_eye_pairs(const HandEyeSynthSettings& settings);

}  // namespace c3reg
