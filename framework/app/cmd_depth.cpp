// `c3reg depth CONFIG --out DIR`: the configured depth estimator's depth for every frame (or a range).
#include <iostream>

#include "c3reg/depth_frames.h"
#include "c3reg/recording/sequence_config.h"
#include "commands.h"
#include "common_flags.h"

namespace c3reg_app {

void add_depth_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand(
      "depth", "Write the configured depth estimator's depth for every frame (C3VD's 16-bit encoding), to look at, "
               "score, or register from with plugin: files");
  struct Args {
    std::string config;
    ConfigFlags flags;
    c3reg::DepthFramesOptions options;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("config", args->config, "Sequence config (YAML), or a C3VD working folder (config.ini)")->required();
  cmd->add_option("--out", args->options.out_dir, "Output folder (made whole or not at all)")->required();
  cmd->add_option("--first", args->options.first_frame, "First frame")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--last", args->options.last_frame, "Last frame, inclusive (default: the sequence's last)")
      ->check(CLI::NonNegativeNumber);
  add_config_flags(cmd, &args->flags, "depth_estimator.plugin=onnx", false, false);
  add_overwrite_flag(cmd, &args->options.overwrite);
  cmd->callback([action, args]() {
    *action = [args]() {
      c3reg::Config config = c3reg::load_sequence_config(args->config, args->flags.all_sets());
      c3reg::Registry& registry = loaded_registry(plugin_folders(config, args->flags));
      const c3reg::RunConfig run = c3reg::resolve_run_config(std::move(config), registry);
      c3reg::write_estimated_depth(run, registry, args->options, std::cout);
      return 0;
    };
  });
}

}  // namespace c3reg_app
