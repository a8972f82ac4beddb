// `c3reg register CONFIG.yaml`: the main job.
#include <iostream>

#include "c3reg/registration.h"
#include "commands.h"

namespace c3reg_app {

void add_register_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("register", "Register a sequence's video to its mesh (keyframes, edges, CMA-ES)");
  struct Args {
    std::string config;
    std::vector<std::string> sets;
    c3reg::RegisterOptions options;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("config", args->config, "Sequence config (YAML)")->required();
  cmd->add_option("--set", args->sets, "Override a config value, e.g. --set optimizer.population=50 (repeatable)");
  cmd->add_option("--out", args->options.out_dir, "Result folder (default: <config folder>/registration)");
  cmd->add_flag("--overwrite", args->options.overwrite, "Replace an existing result folder once the new one is complete");
  cmd->add_flag("--quiet", args->options.quiet, "No per-generation progress lines");
  cmd->callback([action, args]() {
    *action = [args]() {
      c3reg::Config config = c3reg::Config::load(args->config, args->sets);
      c3reg::Registry& registry = loaded_registry(c3reg::config_plugin_paths(config));
      c3reg::RunConfig run = c3reg::resolve_run_config(std::move(config), registry);
      c3reg::run_registration(run, registry, args->options, std::cout);
      return 0;
    };
  });
}

}  // namespace c3reg_app
