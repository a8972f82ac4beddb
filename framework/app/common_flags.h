// The flags that several commands take (--seed, --threads, --quiet, --plugin-path, --overwrite, --dry-run, --json),
// each defined once here so that its name, type and help text are the same on every command that has it
// (tests/test_cli.cpp compares them across every subcommand's --help).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "c3reg/config.h"

namespace c3reg_app {

CLI::Option* add_seed_flag(CLI::App* cmd, long* seed);
CLI::Option* add_threads_flag(CLI::App* cmd, int* threads);
CLI::Option* add_quiet_flag(CLI::App* cmd, bool* quiet);
CLI::Option* add_plugin_path_flag(CLI::App* cmd, std::vector<std::string>* folders);
CLI::Option* add_overwrite_flag(CLI::App* cmd, bool* overwrite);
CLI::Option* add_dry_run_flag(CLI::App* cmd, bool* dry_run);
CLI::Option* add_json_flag(CLI::App* cmd, bool* json);

// The flags of a command that reads a sequence config: --set, and --seed / --threads as shorthands for
// `--set seed=N` / `--set threads=N` (given after every --set, so they win), and --plugin-path beside the config's
// plugin_paths.
struct ConfigFlags {
  std::vector<std::string> sets;
  long seed = -1;   // < 0: the config's
  int threads = -1;  // < 0: the config's
  std::vector<std::string> plugin_paths;
  std::vector<std::string> all_sets() const;  // `sets` with seed= and threads= appended when given
};
// `set_example` completes the --set help's "e.g. --set ..."; --seed only where the command draws anything at
// random, --threads only where it runs in parallel.
void add_config_flags(CLI::App* cmd, ConfigFlags* flags, const std::string& set_example, bool with_seed,
                      bool with_threads);

// --fov DEG and --size WIDTHxHEIGHT, both required: the pinhole camera of undistort and export.
void add_pinhole_flags(CLI::App* cmd, double* fov_deg, std::string* size);
// Error on a field of view outside (0, 180) degrees or a size that is not WIDTHxHEIGHT (each 1-65536 px), quoting
// the flag; the size into width_px and height_px.
void parse_pinhole_flags(double fov_deg, const std::string& size, int* width_px, int* height_px);

// The config's plugin_paths, then --plugin-path's folders.
std::vector<std::string> plugin_folders(const c3reg::Config& config, const ConfigFlags& flags);

}  // namespace c3reg_app
