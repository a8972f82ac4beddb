// `c3reg undistort CONFIG --fov DEG --size WxH --out DIR [--gt DIR]`: the sequence resampled to a pinhole camera.
#include <iostream>

#include "c3reg/recording/sequence_config.h"
#include "c3reg/recording/undistort.h"
#include "commands.h"
#include "common_flags.h"

namespace c3reg_app {

void add_undistort_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand(
      "undistort", "Resample a sequence (frames, mask, depth, and rendered ground truth) to a pinhole camera");
  struct Args {
    std::string config, size;
    ConfigFlags flags;
    c3reg::UndistortOptions options;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("config", args->config, "Sequence config (YAML, or a C3VD folder / its config.ini)")->required();
  add_pinhole_flags(cmd, &args->options.fov_deg, &args->size);
  cmd->add_option("--out", args->options.out_dir, "Output folder (written whole or not at all)")->required();
  cmd->add_option("--gt", args->options.gt_dir, "A `c3reg rendergt` folder to resample into OUT/gt");
  add_config_flags(cmd, &args->flags, "sequence.num_frames=100", false, true);
  add_overwrite_flag(cmd, &args->options.overwrite);
  cmd->callback([action, args]() {
    *action = [args]() {
      parse_pinhole_flags(args->options.fov_deg, args->size, &args->options.width_px, &args->options.height_px);
      c3reg::Config config = c3reg::load_sequence_config(args->config, args->flags.all_sets());
      c3reg::Registry& registry = loaded_registry(plugin_folders(config, args->flags));
      const c3reg::RunConfig run = c3reg::resolve_run_config(std::move(config), registry);
      c3reg::run_undistort(run, registry, args->options, std::cout);
      return 0;
    };
  });
}

}  // namespace c3reg_app
