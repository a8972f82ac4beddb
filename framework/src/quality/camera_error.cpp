// Per-frame camera poses of a result and of the truth, and the error between them (camera_error.h).
#include "c3reg/quality/camera_error.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/hand_eye.h"
#include "c3reg/pose_log.h"
#include "c3reg/refinement_stage.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"

namespace c3reg {

CameraPoseErrors camera_pose_errors(const std::vector<Eigen::Isometry3d>& T_model_camera_truth,
                                    const std::vector<Eigen::Isometry3d>& T_model_camera) {
  if (T_model_camera_truth.size() != T_model_camera.size())
    fail("internal error: camera_pose_errors: the trajectories differ in length");
  CameraPoseErrors out;
  for (std::size_t f = 0; f < T_model_camera.size(); ++f) {
    const Eigen::AngleAxisd d(T_model_camera_truth[f].linear().transpose() * T_model_camera[f].linear());
    out.rotation_deg.push_back(std::abs(d.angle()) * 180 / 3.14159265358979323846);
    out.translation_mm.push_back((T_model_camera[f].translation() - T_model_camera_truth[f].translation()).norm());
  }
  return out;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(at)), hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

SequenceSettings result_sequence(const YAML::Node& result, const std::string& result_path, bool refined) {
  const YAML::Node config = result.IsMap() ? result["config"] : YAML::Node();
  const YAML::Node seq = config ? config["sequence"] : YAML::Node();
  const YAML::Node config_file = result.IsMap() ? result["config_file"] : YAML::Node();
  if (!seq || !config_file)
    fail(result_path + ": expected config.sequence and config_file (what c3reg register writes) to find the cameras");
  SequenceSettings s;
  try {
    const std::string dir = std::filesystem::path(config_file.as<std::string>()).parent_path().string();
    s.pose_log_path = join_path(dir.empty() ? "." : dir, seq["pose_log"].as<std::string>());
    s.pose_log_order = seq["pose_log_order"] && seq["pose_log_order"].as<std::string>() == "row_major"
                           ? PoseMatrixOrder::RowMajor
                           : PoseMatrixOrder::ColumnMajor;
    s.frame_rate_hz = seq["frame_rate_hz"].as<double>();
    s.pose_start_time_s = seq["pose_start_time_s"].as<double>();
    s.hand_eye.X = isometry_from_row_major(seq["X"].as<std::vector<double>>(), result_path + ": config.sequence.X");
    s.hand_eye.A_cal = isometry_from_row_major(seq["A_cal"].as<std::vector<double>>(), result_path + ": config.sequence.A_cal");
    s.hand_eye.B_cal = isometry_from_row_major(seq["B_cal"].as<std::vector<double>>(), result_path + ": config.sequence.B_cal");
  } catch (const YAML::Exception&) {
    fail(result_path + ": config.sequence: expected pose_log, frame_rate_hz, pose_start_time_s, X, A_cal and B_cal");
  }
  if (refined) read_refined_sequence(result, result_path, &s.hand_eye, &s.pose_start_time_s);
  return s;
}

std::vector<Eigen::Isometry3d> sequence_camera_poses(const SequenceSettings& sequence,
                                                     const Eigen::Isometry3d& T_world_model, int num_frames,
                                                     const std::string& what) {
  const Eigen::Isometry3d T_model_world = T_world_model.inverse();
  const PoseLog log = sequence.read_pose_log();
  std::vector<Eigen::Isometry3d> poses;
  for (int f = 0; f < num_frames; ++f) {
    const double t = sequence.frame_time_s(f);
    if (!(t >= log.first_time_s() && t <= log.last_time_s()))
      fail(log.path() + ": does not cover frame " + std::to_string(f) + " (t = " + number_text(t, 10) + " s) of " + what);
    poses.push_back(T_model_world * camera_pose_from_robot(sequence.hand_eye, log.at(t)));
  }
  return poses;
}

std::vector<Eigen::Isometry3d> result_camera_poses(const YAML::Node& result, const std::string& result_path,
                                                   int num_frames) {
  return sequence_camera_poses(result_sequence(result, result_path),
                               transform_in_yaml(result, result_path, "final_transform"), num_frames,
                               "the result " + result_path);
}

std::vector<Eigen::Isometry3d> truth_camera_poses(const YAML::Node& gt, const std::string& gt_path) {
  const YAML::Node poses = gt.IsMap() ? gt["camera_poses_T_world_camera_row_major"] : YAML::Node();
  if (!poses) return {};
  const Eigen::Isometry3d T_model_world = transform_in_yaml(gt, gt_path, "ground_truth_transform").inverse();
  std::vector<Eigen::Isometry3d> out;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    std::vector<double> values;
    try {
      values = poses[f].as<std::vector<double>>();
    } catch (const YAML::Exception&) {
      fail_at(gt_path, poses[f].Mark().line + 1, "camera_poses_T_world_camera_row_major: expected 16 numbers");
    }
    out.push_back(T_model_world * isometry_from_row_major(
                                      values, gt_path + ":" + std::to_string(poses[f].Mark().line + 1) +
                                                  ": camera_poses_T_world_camera_row_major"));
  }
  return out;
}

}  // namespace c3reg
