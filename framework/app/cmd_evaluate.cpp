// `c3reg evaluate RESULT.yaml --gt GT.yaml`: the paper's equation 8 between a result and the ground truth, the
// displacement of the mesh's vertices (mTRE, which does not depend on where the mesh's origin lies), and, when
// the result reports an uncertainty, the error in its parameters against the reported standard deviations. With a
// gt.yaml that has the true cameras: every frame's camera error (the product a dataset user gets, including the
// hand-eye X and the time offset the result used) and the errors of that X and offset.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/mesh.h"
#include "c3reg/quality/camera_error.h"
#include "c3reg/quality/quality_yaml.h"
#include "c3reg/quality/registration_error.h"
#include "c3reg/refinement_stage.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"
#include "commands.h"
#include "common_flags.h"
#include "result_fields.h"

namespace c3reg_app {

void add_evaluate_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("evaluate", "Rotation and translation error of a registration against ground truth");
  auto result = std::make_shared<std::string>();
  auto gt = std::make_shared<std::string>();
  auto initial = std::make_shared<bool>(false);
  auto mesh_path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  cmd->add_option("result", *result, "result.yaml of a registration")->required();
  cmd->add_option("--gt", *gt, "gt.yaml of a synthetic sequence")->required();
  cmd->add_flag("--initial", *initial, "Also print the error of the initial transform");
  cmd->add_option("--mesh", *mesh_path, "Mesh for mTRE (default: the result's config's sequence.mesh)");
  add_json_flag(cmd, json.get());
  cmd->callback([action, result, gt, initial, mesh_path, json]() {
    *action = [result, gt, initial, mesh_path, json]() {
      ResultFields out;
      Eigen::Isometry3d T_gt = c3reg::read_transform_file(*gt, "ground_truth_transform");
      Eigen::Isometry3d T_final = c3reg::read_transform_file(*result, "final_transform");
      if (*initial) {
        c3reg::TransformError e0 = c3reg::transform_error(T_gt, c3reg::read_transform_file(*result, "initial_transform"));
        out.number("initial_rotation_error_deg", e0.rotation_deg, 4);
        out.number("initial_translation_error_mm", e0.translation_mm, 4);
      }
      c3reg::TransformError e = c3reg::transform_error(T_gt, T_final);
      out.number("rotation_error_deg", e.rotation_deg, 4);
      out.number("translation_error_mm", e.translation_mm, 4);

      const YAML::Node result_yaml = c3reg::load_yaml_file(*result, "registration result");
      std::string mesh_file = *mesh_path;
      if (mesh_file.empty()) {
        // The result's own config names the mesh relative to the config file's folder.
        // A result written by hand (or by another tool) may lack the config: indexing into a missing node throws.
        const YAML::Node config_section = result_yaml["config"];
        const YAML::Node sequence_section = config_section ? config_section["sequence"] : YAML::Node();
        const YAML::Node mesh_node = sequence_section ? sequence_section["mesh"] : YAML::Node();
        const YAML::Node config_node = result_yaml["config_file"];
        if (mesh_node && config_node) {
          const std::string config_dir = std::filesystem::path(config_node.as<std::string>()).parent_path().string();
          mesh_file = c3reg::join_path(config_dir.empty() ? "." : config_dir, mesh_node.as<std::string>());
        }
      }
      if (!mesh_file.empty()) {
        const c3reg::Mesh mesh = c3reg::load_obj(mesh_file);
        if (*initial) {
          const auto d0 = c3reg::mesh_displacement(mesh, T_gt, c3reg::read_transform_file(*result, "initial_transform"));
          out.number("initial_mtre_mean_mm", d0.mean_mm, 4);
          out.number("initial_mtre_max_mm", d0.max_mm, 4);
        }
        const auto d = c3reg::mesh_displacement(mesh, T_gt, T_final);
        out.number("mtre_mean_mm", d.mean_mm, 4);
        out.number("mtre_rms_mm", d.rms_mm, 4);
        out.number("mtre_max_mm", d.max_mm, 4);
      }
      // The product: every frame's camera in the model frame, against the truth's (synthetic sequences).
      const YAML::Node gt_yaml = c3reg::load_yaml_file(*gt, "ground truth");
      const std::vector<Eigen::Isometry3d> truth = c3reg::truth_camera_poses(gt_yaml, *gt);
      // A result written by hand (or by another tool) may lack its config: no cameras then, as no mTRE without a mesh.
      const bool has_config = result_yaml["config"] && result_yaml["config"]["sequence"] && result_yaml["config_file"];
      if (!truth.empty() && has_config) {
        auto print = [&](const std::string& prefix, const c3reg::CameraPoseErrors& errors) {
          for (const auto& [name, values] : {std::pair{"camera_rotation_error", &errors.rotation_deg},
                                             std::pair{"camera_translation_error", &errors.translation_mm}}) {
            const std::string unit = values == &errors.rotation_deg ? "_deg" : "_mm";
            out.number(prefix + name + "_median" + unit, c3reg::quantile(*values, 0.5), 4);
            out.number(prefix + name + "_p95" + unit, c3reg::quantile(*values, 0.95), 4);
            out.number(prefix + name + "_max" + unit, c3reg::quantile(*values, 1.0), 4);
          }
        };
        const int frames = static_cast<int>(truth.size());
        print("", c3reg::camera_pose_errors(truth, c3reg::result_camera_poses(result_yaml, *result, frames)));
        // A refined result also says what the model-only stages gave, with the config's X and offset.
        if (result_yaml["refinement"] && result_yaml["refinement"]["model_only_transform"])
          print("model_only_",
                c3reg::camera_pose_errors(
                    truth, c3reg::sequence_camera_poses(
                               c3reg::result_sequence(result_yaml, *result, false),
                               c3reg::transform_in_yaml(result_yaml["refinement"], *result + ": refinement",
                                                        "model_only_transform"),
                               frames, "the result " + *result)));
      }
      // The hand-eye X and the pose-log offset the result used (refined, or its config's), against the truth.
      if (gt_yaml["hand_eye_X_row_major"] && gt_yaml["pose_start_time_s"] && has_config) {
        const c3reg::SequenceSettings used = c3reg::result_sequence(result_yaml, *result);
        Eigen::Isometry3d X_true;
        double pose_start_true = 0;
        try {
          X_true = c3reg::isometry_from_row_major(gt_yaml["hand_eye_X_row_major"].as<std::vector<double>>(),
                                                  *gt + ": hand_eye_X_row_major");
          pose_start_true = gt_yaml["pose_start_time_s"].as<double>();
        } catch (const YAML::Exception&) {
          c3reg::fail(*gt + ": expected hand_eye_X_row_major (16 numbers) and pose_start_time_s (a number)");
        }
        const Eigen::Isometry3d d = X_true.inverse() * used.hand_eye.X;
        out.number("hand_eye_rotation_error_deg", Eigen::AngleAxisd(d.linear()).angle() * 180 / 3.14159265358979323846, 4);
        out.number("hand_eye_translation_error_mm", d.translation().norm(), 4);
        out.number("time_offset_error_s", used.pose_start_time_s - pose_start_true, 5);
      }
      c3reg::ReportedUncertainty u;
      if (c3reg::read_reported_uncertainty(result_yaml, *result, &u)) {
        // The truth in the result's own parameters, against what the result said of itself.
        const c3reg::TransformParams delta = c3reg::pivot_params_error(T_gt, T_final, u.pivot_model_mm);
        double worst_z = 0;
        for (int i = 0; i < 6; ++i) {
          const double z = std::abs(delta[i]) / u.sigma[i];
          worst_z = std::max(worst_z, z);
          const std::string param = std::string(c3reg::transform_param_name(i)) + (i < 3 ? "_deg" : "_mm");
          out.number("error_" + param, c3reg::transform_param_display(i, delta[i]), 5);
          out.number("sigma_" + param, c3reg::transform_param_display(i, u.sigma[i]), 5);
        }
        out.number("max_error_in_sigma", worst_z, 3);
        out.flag("within_3_sigma", worst_z <= 3);
      }
      out.print(stdout, *json);
      return 0;
    };
  });
}

}  // namespace c3reg_app
