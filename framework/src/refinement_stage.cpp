// The joint refinement of the model transform, the hand-eye X and the pose-log time offset (refinement_stage.h).
#include "c3reg/refinement_stage.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "c3reg/config.h"
#include "c3reg/edge_objective.h"
#include "c3reg/error.h"
#include "c3reg/mesh_simplify.h"
#include "c3reg/quality/uncertainty.h"
#include "c3reg/sequence_inputs.h"
#include "c3reg/transform_file.h"

namespace c3reg {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// K frames evenly from the first to the last (the ends included: the longest baseline in time).
std::vector<int> spread_frames(int num_frames, int K) {
  K = std::min(K, num_frames);
  std::vector<int> frames;
  for (int i = 0; i < K; ++i) {
    const int f = K == 1 ? 0 : static_cast<int>(std::lround(static_cast<double>(i) * (num_frames - 1) / (K - 1)));
    if (frames.empty() || f > frames.back()) frames.push_back(f);
  }
  return frames;
}

std::string names_text(const std::vector<int>& params) {
  std::string out;
  for (int i : params) out += (out.empty() ? "" : ", ") + joint_param_name(i);
  return out;
}

}  // namespace

CameraRefinementResult refine_cameras(const RunConfig& run, const Registry& registry, const RegistrationInputs& in,
                                      const Eigen::Isometry3d& T_model_only, std::ostream& log,
                                      const std::function<void(const GenerationReport&)>& on_generation) {
  const auto t0 = std::chrono::steady_clock::now();
  const RegistrationSettings& reg = run.registration;
  const SequenceSettings& seq = run.sequence;
  CameraRefinementResult out;
  out.T_model_only = T_model_only;
  out.frames = spread_frames(in.num_frames, reg.refine_keyframes);
  if (out.frames.size() < 3)
    fail(run.config.path() + ": registration.refine needs at least 3 frames to spread its keyframes over; the "
                             "sequence has " + std::to_string(in.num_frames));
  std::vector<double> times;
  for (int f : out.frames) {
    const double t = seq.frame_time_s(f);
    if (!(t >= in.pose_log->first_time_s() && t <= in.pose_log->last_time_s()))
      fail(in.pose_log->path() + ": does not cover frame " + std::to_string(f) + " (t = " + number_text(t, 10) +
           " s), which registration.refine spreads its keyframes to: the log spans [" +
           number_text(in.pose_log->first_time_s(), 10) + ", " + number_text(in.pose_log->last_time_s(), 10) + "] s");
    times.push_back(t);
  }
  out.scale = reg.refine_scale > 0 ? reg.refine_scale : reg.scales.back();
  const std::shared_ptr<const CameraModel> camera = camera_at_scale(in.camera, out.scale);
  out.width_px = camera->width_px();
  out.height_px = camera->height_px();

  std::vector<cv::Mat> targets;
  std::vector<Eigen::Isometry3d> T_world_camera;
  for (std::size_t k = 0; k < out.frames.size(); ++k) {
    targets.push_back(frame_target_image(run, in, out.frames[k]));
    T_world_camera.push_back(camera_pose_from_robot(seq.hand_eye, in.pose_log->at(times[k])));
  }
  TransformParams half6;
  half6 << Eigen::Vector3d::Constant(reg.refine_rotation_bound_rad), Eigen::Vector3d::Constant(reg.refine_translation_bound_mm);
  const auto objective = make_objective_at(run, in, *camera, T_world_camera, targets, out.frames, T_model_only, half6);
  const CameraTrajectoryModel model(*in.pose_log, seq.hand_eye, times, T_model_only, objective->pivot_model_mm());

  // The box: the model's and the hand-eye correction's angles and translations alike (the model takes up what the
  // correction moves), and the time offset within what the log covers.
  double time_bound = reg.refine_time_bound_s;
  // Room for the σ's differences at a face (1e-4 s) and for rounding of time sums.
  const double usable_margin_s = model.time_margin_s() - 1e-3;
  if (reg.refines_time_offset() && usable_margin_s < time_bound) {
    time_bound = std::max(0.0, usable_margin_s);
    log << "refinement: the pose log covers the first and last frames with " << number_text(time_bound, 4)
        << " s to spare: the time offset is searched within ± that, not ± " << number_text(reg.refine_time_bound_s, 4)
        << " s\n";
  }
  out.half_range << half6, half6, time_bound;
  std::vector<bool> free(kJointParams, false);
  for (int i = 0; i < 6; ++i) free[i] = true;
  for (int i = 6; i < 12; ++i) free[i] = reg.refines_handeye();
  free[12] = reg.refines_time_offset() && time_bound > 0;
  // What is not asked for has no range: the Jacobian below then never moves it (nor reads the log past its ends).
  for (int i = 0; i < kJointParams; ++i)
    if (!free[i]) out.half_range[i] = 0;

  // What the trajectory can observe, from the cameras alone (no render). The lever turns a camera's rotation into
  // the mm it moves what the camera sees: the targets' median depth, or 20 mm (a colon's) where the targets have no
  // depth (colour and edges domains).
  const double median_depth = in.domain == FeatureDomain::Depth ? nearest_depth_mm(targets, 0.5) : 0.0;
  out.lever_mm = median_depth > 0 ? median_depth : 20.0;
  const Eigen::MatrixXd J = camera_pose_jacobian(model, JointParams::Zero(), out.half_range, out.lever_mm);
  out.observability = fix_unobservable(J, free, reg.refine_min_observable);
  out.searched = out.observability.free;
  std::vector<int> index;  // searched parameter of each coordinate of the optimizer's box
  for (int i = 0; i < kJointParams; ++i)
    if (out.searched[i]) index.push_back(i);
  for (int i = 0; i < kJointParams; ++i)
    if (!out.searched[i]) out.half_range[i] = 0;

  std::string searched_names;
  for (int i : index)
    if (i >= 6) searched_names += (searched_names.empty() ? "" : ", ") + joint_param_name(i);
  log << "refinement: " << out.frames.size() << " keyframes from frame " << out.frames.front() << " to "
      << out.frames.back() << " at scale " << number_text(out.scale) << " (" << out.width_px << "x" << out.height_px
      << "), the model with " << (searched_names.empty() ? "nothing else" : searched_names) << "\n";
  if (!out.observability.fixed.empty())
    log << "refinement: not observable from this trajectory, kept at the config's value: "
        << names_text(out.observability.fixed) << "\n";

  auto params_of = [&](const Eigen::VectorXd& x) {
    JointParams p = JointParams::Zero();
    for (std::size_t j = 0; j < index.size(); ++j) p[index[j]] = x[static_cast<Eigen::Index>(j)] * out.half_range[index[j]];
    return p;
  };
  BatchObjective batch = refuse_flat_objective(
      [&](const std::vector<Eigen::VectorXd>& xs) {
        std::vector<std::vector<Eigen::Isometry3d>> poses;
        poses.reserve(xs.size());
        for (const auto& x : xs) poses.push_back(model.T_model_camera(params_of(x)));
        return objective->evaluate_camera_poses(poses);
      },
      "the refinement (scale " + number_text(out.scale) + ", loss '" + run.loss.name + "')");
  const ComponentChoice& choice = run.optimizer_stages.back();
  out.optimizer = choice.name;
  auto optimizer = registry.create<Optimizer>(choice.name, choice.params);
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(index.size()));
  out.loss_before = objective->evaluate_camera_poses({model.T_model_camera(JointParams::Zero())})[0];
  out.result = optimizer->minimize(batch, x0, on_generation);
  // Keep the start if the optimizer did not beat it.
  if (out.result.best_x.size() == x0.size() && out.result.best_value <= out.loss_before) {
    out.best = params_of(out.result.best_x);
    out.loss_after = out.result.best_value;
  } else {
    out.loss_after = out.loss_before;
  }

  // σ of what was searched: the resolution term of the model-only report, over every searched parameter at once,
  // so the model's σ includes what trading off against X and the offset costs.
  const int n = static_cast<int>(index.size());
  const std::vector<Eigen::Isometry3d> at = model.T_model_camera(out.best);
  const Eigen::MatrixXd F = edge_information(
      *objective, *camera, at, n, 1e-4,
      [&](std::size_t k, int i, double step) {
        JointParams p = out.best;
        p[index[static_cast<std::size_t>(i)]] += step;
        return model.T_model_camera(p, k);
      },
      &out.edge_pixels);
  out.sigma = JointParams::Zero();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(F);
  const bool definite = out.edge_pixels > 0 && eigen.eigenvalues().minCoeff() > 1e-12 * eigen.eigenvalues().maxCoeff();
  out.edge_error = in.edge_error;
  const double c = out.edge_error.px;
  for (int j = 0; j < n; ++j)
    out.sigma[index[static_cast<std::size_t>(j)]] = definite ? c * std::sqrt(F.inverse()(j, j)) : kInf;
  out.applied = model.apply(out.best);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

YAML::Node refinement_yaml(const CameraRefinementResult& r, const SequenceSettings& sequence) {
  YAML::Node n;
  std::vector<std::string> refined{"model"};
  for (int i = 6; i < kJointParams; ++i)
    if (r.searched[i]) {
      refined.push_back(i == 12 ? "time_offset" : "handeye");
      if (i < 12) i = 11;  // one "handeye" for its six
    }
  n["refined"] = refined;
  n["refined"].SetStyle(YAML::EmitterStyle::Flow);
  n["keyframes"] = r.frames;
  n["keyframes"].SetStyle(YAML::EmitterStyle::Flow);
  n["scale"] = r.scale;
  n["image_px"] = std::vector<int>{r.width_px, r.height_px};
  n["image_px"].SetStyle(YAML::EmitterStyle::Flow);
  n["optimizer"] = r.optimizer;
  n["evaluations"] = r.result.evaluations;
  n["generations"] = r.result.generations;
  n["stop_reason"] = stop_reason_name(r.result.stop_reason);
  n["loss_before"] = r.loss_before;
  n["loss_after"] = r.loss_after;
  n["wall_time_s"] = r.wall_time_s;
  // What later tools read: eq. 2 with this X (A_cal and B_cal unchanged), frame f at pose_start_time_s + f / fps.
  n["hand_eye_X_row_major"] = flow_list(matrix_row_major(r.applied.hand_eye.X));
  n["pose_start_time_s"] = sequence.pose_start_time_s + r.applied.time_offset_s;
  n["time_offset_change_s"] = r.applied.time_offset_s;
  // The model-only stages' transform, for the config's X and offset: what the refinement is compared against.
  n["model_only_transform"] = transform_yaml(r.T_model_only);
  YAML::Node params;
  for (int i = 0; i < kJointParams; ++i) {
    YAML::Node p;
    const char* unit = joint_param_unit(i);
    p["change"] = joint_param_display(i, r.best[i]);
    p["searched"] = static_cast<bool>(r.searched[i]);
    if (r.searched[i]) p["sigma"] = joint_param_display(i, r.sigma[i]);
    if (r.searched[i]) p["bound"] = joint_param_display(i, r.half_range[i]);
    p["observable_fraction"] = r.observability.fraction[i];
    p["unit"] = unit;
    params[joint_param_name(i)] = p;
  }
  n["parameters"] = params;
  YAML::Node fixed(YAML::NodeType::Sequence);
  for (int i : r.observability.fixed) fixed.push_back(joint_param_name(i));
  fixed.SetStyle(YAML::EmitterStyle::Flow);
  n["not_observable"] = fixed;
  n["observability_lever_mm"] = r.lever_mm;
  n["edge_pixels"] = r.edge_pixels;
  n["edge_error_px"] = r.edge_error.px;  // as the model-only uncertainty records it
  n["edge_error_from"] = r.edge_error.from;
  return n;
}

bool read_refined_sequence(const YAML::Node& result, const std::string& path, HandEye* hand_eye,
                           double* pose_start_time_s) {
  const YAML::Node n = result.IsMap() ? result["refinement"] : YAML::Node();
  if (!n) return false;
  try {
    hand_eye->X = isometry_from_row_major(n["hand_eye_X_row_major"].as<std::vector<double>>(),
                                          path + ": refinement.hand_eye_X_row_major");
    *pose_start_time_s = n["pose_start_time_s"].as<double>();
  } catch (const YAML::Exception&) {
    fail(path + ": refinement: expected hand_eye_X_row_major (16 numbers) and pose_start_time_s (a number)");
  }
  return true;
}

}  // namespace c3reg
