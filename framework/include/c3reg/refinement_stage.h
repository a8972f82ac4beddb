// The registration's joint refinement stage (registration.refine): after the model-only stages, the model
// transform is searched again together with a hand-eye correction and the pose-log time offset, over keyframes
// spread through the whole video (drift shows only across time), at one scale. Camera parameters that the
// trajectory cannot observe are kept at the config's values (camera_refinement.h); each searched one is reported
// with a standard deviation from the loss's edge information, the model-only report's resolution term
// (uncertainty.h) over all the searched parameters at once.
#pragma once

#include <functional>
#include <ostream>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "c3reg/camera_refinement.h"
#include "c3reg/optimizer.h"
#include "c3reg/registration_inputs.h"
#include "c3reg/run_config.h"

namespace c3reg {

struct CameraRefinementResult {
  std::vector<int> frames;          // the refinement's keyframes
  double scale = 1;
  int width_px = 0, height_px = 0;
  std::string optimizer;
  JointParams half_range = JointParams::Zero();  // 0 where a parameter is not searched
  JointParams best = JointParams::Zero();        // absolute (rad, mm, s) about the model-only result and config
  Observability observability;
  std::vector<bool> searched;                    // free after the observability test and registration.refine
  JointParams sigma = JointParams::Zero();       // 1σ of each searched parameter (infinite: no minimum)
  CameraTrajectoryModel::Applied applied;        // X', pose-log offset and the model transform for eq. 2 with X'
  Eigen::Isometry3d T_model_only = Eigen::Isometry3d::Identity();  // where it started: the model-only stages' result
  double loss_before = 0, loss_after = 0;        // mean keyframe loss at the model-only result and after
  OptimizerResult result;
  long edge_pixels = 0;
  EdgeErrorChoice edge_error;                    // the c of sigma's resolution term, and where it came from
  double lever_mm = 0;                           // the observability test's rotation-to-translation scale
  double wall_time_s = 0;
};

// Runs the refinement from the model-only result T_model_only (world <- model). on_generation as a stage's.
CameraRefinementResult refine_cameras(const RunConfig& run, const Registry& registry, const RegistrationInputs& inputs,
                                      const Eigen::Isometry3d& T_model_only, std::ostream& log,
                                      const std::function<void(const GenerationReport&)>& on_generation);

// result.yaml's `refinement` section: what was refined, the refined X (hand_eye_X, with A_cal and B_cal as they
// were) and pose_start_time_s, each parameter's change and σ, what was not observable and why.
YAML::Node refinement_yaml(const CameraRefinementResult& r, const SequenceSettings& sequence);

// What a result.yaml's refinement section sets for later tools: the hand-eye calibration and the pose-log time of
// frame 0. False when the result has none (the config's then hold); Error naming `path` when it is malformed.
bool read_refined_sequence(const YAML::Node& result, const std::string& path, HandEye* hand_eye,
                           double* pose_start_time_s);

}  // namespace c3reg
