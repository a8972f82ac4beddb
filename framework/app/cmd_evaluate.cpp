// `c3reg evaluate RESULT.yaml --gt GT.yaml`: the paper's equation 8 between a result and the ground truth.
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <iostream>

#include "c3reg/error.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"
#include "commands.h"

namespace c3reg_app {

void add_evaluate_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("evaluate", "Rotation and translation error of a registration against ground truth");
  auto result = std::make_shared<std::string>();
  auto gt = std::make_shared<std::string>();
  auto initial = std::make_shared<bool>(false);
  cmd->add_option("result", *result, "result.yaml of a registration")->required();
  cmd->add_option("--gt", *gt, "gt.yaml of a synthetic sequence")->required();
  cmd->add_flag("--initial", *initial, "Also print the error of the initial transform");
  cmd->callback([action, result, gt, initial]() {
    *action = [result, gt, initial]() {
      Eigen::Isometry3d T_gt = c3reg::read_transform_file(*gt, "ground_truth_transform");
      Eigen::Isometry3d T_final = c3reg::read_transform_file(*result, "final_transform");
      if (*initial) {
        c3reg::TransformError e0 = c3reg::transform_error(T_gt, c3reg::read_transform_file(*result, "initial_transform"));
        std::printf("initial_rotation_error_deg: %.4f\ninitial_translation_error_mm: %.4f\n", e0.rotation_deg,
                    e0.translation_mm);
      }
      c3reg::TransformError e = c3reg::transform_error(T_gt, T_final);
      std::printf("rotation_error_deg: %.4f\ntranslation_error_mm: %.4f\n", e.rotation_deg, e.translation_mm);
      return 0;
    };
  });
}

}  // namespace c3reg_app
