// What a dataset user gets from a registration is a camera pose in the model frame for every frame: the model
// transform, the hand-eye calibration and the video/pose-log offset together. Equation 8 measures only the first;
// this measures the product, each frame's camera against the truth.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "c3reg/run_config.h"

namespace YAML {
class Node;
}

namespace c3reg {

struct CameraPoseErrors {
  std::vector<double> rotation_deg;    // per frame: the angle of R_truthᵀ·R
  std::vector<double> translation_mm;  // per frame: the distance between the camera centres
};
CameraPoseErrors camera_pose_errors(const std::vector<Eigen::Isometry3d>& T_model_camera_truth,
                                    const std::vector<Eigen::Isometry3d>& T_model_camera);
// The q-quantile (0..1, linear between order statistics) of values; NaN for none.
double quantile(std::vector<double> values, double q);

// The sequence a result.yaml's cameras come from: its config's pose log (relative to its config_file), frame rate,
// hand-eye calibration and pose_start_time_s, with `refined` the refined X and offset of its `refinement` section
// where it has one. Error naming the file when something is missing.
SequenceSettings result_sequence(const YAML::Node& result, const std::string& result_path, bool refined = true);
// Every frame's camera in the model frame: T_world_model⁻¹ · eq. 2 at the sequence's frame times. Error naming the
// log and `what` when it does not cover a frame.
std::vector<Eigen::Isometry3d> sequence_camera_poses(const SequenceSettings& sequence,
                                                     const Eigen::Isometry3d& T_world_model, int num_frames,
                                                     const std::string& what);
// Both for a result.yaml as it stands: its final_transform with its refined (or config's) cameras.
std::vector<Eigen::Isometry3d> result_camera_poses(const YAML::Node& result, const std::string& result_path,
                                                   int num_frames);
// The true cameras of a synthetic sequence's gt.yaml (camera_poses_T_world_camera_row_major and the ground-truth
// model transform); empty when the file has no per-frame poses.
std::vector<Eigen::Isometry3d> truth_camera_poses(const YAML::Node& gt, const std::string& gt_path);

}  // namespace c3reg
