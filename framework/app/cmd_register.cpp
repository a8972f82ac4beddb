// `c3reg register CONFIG.yaml`: the main job.
#include <iostream>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/recording/c3vd_folder.h"
#include "c3reg/recording/sequence_config.h"
#include "c3reg/registration.h"
#include "c3reg/transform.h"
#include "commands.h"
#include "common_flags.h"
#include "c3reg/progress.h"

namespace c3reg_app {

void add_register_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("register", "Register a sequence's video to its mesh (keyframes, edges, CMA-ES)");
  struct Args {
    std::string config;
    ConfigFlags flags;
    c3reg::RegisterOptions options;
    bool write_transform = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("config", args->config, "Sequence config (YAML), or a C3VD working folder (config.ini)")->required();
  add_config_flags(cmd, &args->flags,
                   "optimizer.population=50 (every stage) or --set optimizer.2.population=24 (stage 2 of a list)", true,
                   true);
  cmd->add_option("--out", args->options.out_dir,
                  "Result folder (default: <config folder>/registration; FOLDER/results for a C3VD folder)");
  cmd->add_flag("--write-transform", args->write_transform,
                "Write the registered transform into the config as its initial transform (C3VD: modelTransform), "
                "where rendergt and align read it");
  add_overwrite_flag(cmd, &args->options.overwrite);
  add_quiet_flag(cmd, &args->options.quiet);
  add_dry_run_flag(cmd, &args->options.dry_run);
  cmd->callback([action, args]() {
    *action = [args]() {
      c3reg::Config config = c3reg::load_sequence_config(args->config, args->flags.all_sets());
      c3reg::Registry& registry = loaded_registry(plugin_folders(config, args->flags));
      c3reg::RunConfig run = c3reg::resolve_run_config(config, registry);
      if (args->write_transform && run.registration.refine != "model")
        c3reg::fail(config.path() + ": --write-transform writes only sequence.initial_transform, and the transform of "
                    "registration.refine: " + run.registration.refine + " holds only with its refined hand-eye X and "
                    "offset: use the result.yaml (rendergt --transform, landscape --transform) instead");
      c3reg::RegisterOptions options = args->options;
      // The authors' layout keeps registration results in results/.
      if (options.out_dir.empty() && c3reg::is_c3vd_folder(args->config))
        options.out_dir = c3reg::join_path(c3reg::c3vd_folder_of(args->config), "results");
      // The log goes to stdout: its per-generation line redraws in place only when stdout is a terminal.
      options.progress_terminal = c3reg::stdout_is_terminal();
      const Eigen::Isometry3d T_final = c3reg::run_registration(run, registry, options, std::cout);
      if (args->write_transform && !options.dry_run) {
        const c3reg::TransformParams p = c3reg::params_from_transform(T_final);
        c3reg::update_sequence_config(config, c3reg::SequenceValue::InitialTransform,
                                      std::vector<double>(p.data(), p.data() + 6));
        std::cout << "wrote the registered transform into " << config.path() << "\n";
      }
      return 0;
    };
  });
}

}  // namespace c3reg_app
