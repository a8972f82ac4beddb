// The c3reg program's subcommands: each adds itself to the CLI11 app and runs when chosen.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "c3reg/plugin.h"

namespace c3reg_app {

// A subcommand's action; it throws c3reg::Error on bad input and returns the exit code otherwise.
using Action = std::function<int()>;

void add_plugins_command(CLI::App& app, Action* action);
void add_register_command(CLI::App& app, Action* action);
void add_evaluate_command(CLI::App& app, Action* action);
void add_synth_commands(CLI::App& app, Action* action);
void add_bench_commands(CLI::App& app, Action* action);
void add_rendergt_command(CLI::App& app, Action* action);
void add_sweep_command(CLI::App& app, Action* action);
void add_landscape_command(CLI::App& app, Action* action);  // `c3reg landscape`: the loss around a transform
void add_bench_compare_command(CLI::App& bench, Action* action);  // `c3reg bench compare`
// Real recordings: from raw files to a registered sequence.
void add_sync_command(CLI::App& app, Action* action);        // `c3reg sync`: video / pose-log time offset
void add_calibrate_commands(CLI::App& app, Action* action);  // `c3reg calibrate handeye`
void add_calibrate_omni_command(CLI::App& calibrate, Action* action);  // `c3reg calibrate omni`
void add_mask_command(CLI::App& app, Action* action);        // `c3reg mask`: the scope's corner mask
void add_undistort_command(CLI::App& app, Action* action);   // `c3reg undistort`: omni -> pinhole
void add_align_command(CLI::App& app, Action* action);       // `c3reg align`: manual initial transform
void add_import_command(CLI::App& app, Action* action);      // `c3reg import c3vd`: config.ini -> YAML
void add_report_command(CLI::App& app, Action* action);      // `c3reg report`: one HTML page about a folder
void add_export_commands(CLI::App& app, Action* action);     // `c3reg export colmap|nerfstudio`
void add_depth_command(CLI::App& app, Action* action);       // `c3reg depth`: the depth estimator's frames

// Loads the plugins of the default folders, `extra` and $C3REG_PLUGIN_PATH into a process-wide registry.
c3reg::Registry& loaded_registry(const std::vector<std::string>& extra);

}  // namespace c3reg_app
