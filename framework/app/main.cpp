// c3reg: the command-line program. Parses the subcommand, runs it, and turns any c3reg::Error into one line on
// stderr and exit code 1, a usage error into one line and exit code 2 (usage_error.h).
#include <CLI/CLI.hpp>
#include <iostream>

#include "c3reg/error.h"
#include "c3reg/interrupt.h"
#include "c3reg/version.h"
#include "commands.h"
#include "usage_error.h"

namespace c3reg_app {

c3reg::Registry& loaded_registry(const std::vector<std::string>& extra) {
  static c3reg::Registry registry;
  static bool loaded = false;
  if (!loaded) {
    c3reg::load_plugins(&registry, extra);
    loaded = true;
    // A library that cannot be loaded does not stop a command that does not need it; a config that names one of
    // its components is refused with this message again (Registry::require).
    for (const auto& problem : registry.load_problems()) std::cerr << "c3reg: warning: " << problem << "\n";
  }
  return registry;
}

}  // namespace c3reg_app

int main(int argc, char** argv) {
  c3reg::install_interrupt_cleanup();  // Ctrl-C or a kill must not leave half-written result folders behind
  CLI::App app{"c3reg: register endoscope video to a known 3D model (the C3VD method on CPUs) and render its ground truth"};
  app.set_version_flag("-V,--version", std::string("c3reg ") + C3REG_VERSION + " (commit " + C3REG_GIT_COMMIT + ")");
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 success; 1 bad input or a failed run (one 'c3reg: error:' line says which); 2 usage error "
      "(unknown command or option, missing or malformed argument); 128+N ended by signal N (130 Ctrl-C, 143 "
      "SIGTERM), its partial output removed.\nRun 'c3reg COMMAND --help' for a command's options.");
  c3reg_app::Action action;
  c3reg_app::add_register_command(app, &action);
  c3reg_app::add_rendergt_command(app, &action);
  c3reg_app::add_evaluate_command(app, &action);
  c3reg_app::add_sweep_command(app, &action);
  c3reg_app::add_landscape_command(app, &action);
  c3reg_app::add_synth_commands(app, &action);
  c3reg_app::add_bench_commands(app, &action);
  c3reg_app::add_import_command(app, &action);
  c3reg_app::add_sync_command(app, &action);
  c3reg_app::add_calibrate_commands(app, &action);
  c3reg_app::add_mask_command(app, &action);
  c3reg_app::add_undistort_command(app, &action);
  c3reg_app::add_export_commands(app, &action);
  c3reg_app::add_depth_command(app, &action);
  c3reg_app::add_align_command(app, &action);
  c3reg_app::add_report_command(app, &action);
  c3reg_app::add_plugins_command(app, &action);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return c3reg_app::report_parse_error(app, e, std::vector<std::string>(argv + 1, argv + argc));
  }
  try {
    return action ? action() : c3reg_app::kExitOk;
  } catch (const c3reg::Error& e) {
    std::cerr << "c3reg: error: " << e.what() << "\n";
    return c3reg_app::kExitError;
  } catch (const std::exception& e) {
    std::cerr << "c3reg: error: " << e.what() << "\n";
    return c3reg_app::kExitError;
  }
}
