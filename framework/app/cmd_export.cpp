// `c3reg export colmap|nerfstudio RENDERGT_DIR --fov DEG --size WxH --out DIR`: ground truth for training tools.
#include <yaml-cpp/yaml.h>

#include <iostream>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/export/training_export.h"
#include "c3reg/recording/sequence_config.h"
#include "commands.h"
#include "common_flags.h"

namespace c3reg_app {

namespace {

// The sequence config the ground truth was rendered from: --config, or the one rendergt.yaml names.
std::string rendered_config(const std::string& gt_dir, const std::string& given) {
  if (!given.empty()) return given;
  const std::string record = c3reg::join_path(gt_dir, "rendergt.yaml");
  const YAML::Node node = c3reg::load_yaml_file(record, "file (expected a `c3reg rendergt` output folder)");
  const std::string path = node.IsMap() && node["config_file"] ? node["config_file"].as<std::string>("") : "";
  if (path.empty()) c3reg::fail(record + ": no config_file; pass the sequence's config with --config");
  if (!c3reg::path_exists(path))
    c3reg::fail(record + ": its config_file '" + path + "' does not exist from here (rendergt records the path it was "
                "given); pass the sequence's config with --config");
  return path;
}

void add_format(CLI::App* parent, Action* action, c3reg::ExportFormat format, const std::string& name,
                const std::string& help) {
  auto* cmd = parent->add_subcommand(name, help);
  struct Args {
    std::string gt_dir, config, size;
    ConfigFlags flags;
    c3reg::TrainingExportOptions options;
  };
  auto args = std::make_shared<Args>();
  args->options.format = format;
  cmd->add_option("rendergt_dir", args->options.gt_dir, "A complete `c3reg rendergt` output folder")->required();
  cmd->add_option("--config", args->config,
                  "The sequence config it was rendered from (default: the config_file its rendergt.yaml names)");
  add_pinhole_flags(cmd, &args->options.fov_deg, &args->size);
  cmd->add_option("--out", args->options.out_dir, "Output folder (written whole or not at all)")->required();
  cmd->add_option("--points", args->options.max_points,
                  "About how many surface points to sample from the depth (0: none)")
      ->capture_default_str()
      ->check(CLI::Range(0L, 100000000L));
  add_config_flags(cmd, &args->flags, "sequence.rgb_folder=frames", false, true);
  add_overwrite_flag(cmd, &args->options.overwrite);
  cmd->callback([action, args]() {
    *action = [args]() {
      parse_pinhole_flags(args->options.fov_deg, args->size, &args->options.width_px, &args->options.height_px);
      const std::string config_path = rendered_config(args->options.gt_dir, args->config);
      c3reg::Config config = c3reg::load_sequence_config(config_path, args->flags.all_sets());
      c3reg::Registry& registry = loaded_registry(plugin_folders(config, args->flags));
      const c3reg::RunConfig run = c3reg::resolve_run_config(std::move(config), registry);
      c3reg::run_training_export(run, registry, args->options, std::cout);
      return 0;
    };
  });
}

}  // namespace

void add_export_commands(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("export", "Hand a rendergt folder to training tools (COLMAP, nerfstudio)");
  cmd->require_subcommand(1);
  add_format(cmd, action, c3reg::ExportFormat::Colmap, "colmap",
             "COLMAP text model (PINHOLE camera, posed images, surface points) with undistorted frames, depth and masks");
  add_format(cmd, action, c3reg::ExportFormat::Nerfstudio, "nerfstudio",
             "nerfstudio transforms.json (OpenGL camera-to-world, depth, mask) and sparse_pc.ply");
}

}  // namespace c3reg_app
