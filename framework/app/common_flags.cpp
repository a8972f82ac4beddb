// The shared flags' definitions (see common_flags.h).
#include "common_flags.h"

#include <cstdio>

#include "c3reg/error.h"
#include "c3reg/run_config.h"

namespace c3reg_app {

CLI::Option* add_seed_flag(CLI::App* cmd, long* seed) {
  return cmd->add_option("--seed", *seed, "Seed of every random draw (the same seed gives the same output)")
      ->check(CLI::Range(0L, 2147483647L));
}

CLI::Option* add_threads_flag(CLI::App* cmd, int* threads) {
  return cmd->add_option("--threads", *threads, "Threads to use (0 = one per core)")->check(CLI::Range(0, 1024));
}

CLI::Option* add_quiet_flag(CLI::App* cmd, bool* quiet) {
  return cmd->add_flag("--quiet", *quiet, "No progress output (results and errors still print)");
}

CLI::Option* add_plugin_path_flag(CLI::App* cmd, std::vector<std::string>* folders) {
  return cmd->add_option("--plugin-path", *folders, "Extra plugin folder (repeatable; also $C3REG_PLUGIN_PATH)");
}

CLI::Option* add_overwrite_flag(CLI::App* cmd, bool* overwrite) {
  // One text for every command: what "existing output" is and what happens without the flag is in each
  // command's own --out help and in README.
  return cmd->add_flag("--overwrite", *overwrite,
                       "Replace an existing output, once the new one is complete (without it: refuse; rendergt: "
                       "resume)");
}

CLI::Option* add_dry_run_flag(CLI::App* cmd, bool* dry_run) {
  return cmd->add_flag("--dry-run", *dry_run,
                       "Check the inputs, print the resolved config and what would run; run and write nothing");
}

CLI::Option* add_json_flag(CLI::App* cmd, bool* json) {
  return cmd->add_flag("--json", *json, "Print the results as one JSON object on stdout (notes go to stderr)");
}

std::vector<std::string> ConfigFlags::all_sets() const {
  std::vector<std::string> out = sets;
  if (seed >= 0) out.push_back("seed=" + std::to_string(seed));
  if (threads >= 0) out.push_back("threads=" + std::to_string(threads));
  return out;
}

std::vector<std::string> plugin_folders(const c3reg::Config& config, const ConfigFlags& flags) {
  std::vector<std::string> folders = c3reg::config_plugin_paths(config);
  folders.insert(folders.end(), flags.plugin_paths.begin(), flags.plugin_paths.end());
  return folders;
}

void add_config_flags(CLI::App* cmd, ConfigFlags* flags, const std::string& set_example, bool with_seed,
                      bool with_threads) {
  cmd->add_option("--set", flags->sets, "Override a config value, e.g. --set " + set_example + " (repeatable)");
  if (with_seed) add_seed_flag(cmd, &flags->seed);
  if (with_threads) add_threads_flag(cmd, &flags->threads);
  add_plugin_path_flag(cmd, &flags->plugin_paths);
}

void add_pinhole_flags(CLI::App* cmd, double* fov_deg, std::string* size) {
  cmd->add_option("--fov", *fov_deg, "Horizontal field of view of the pinhole camera (deg, full width)")->required();
  cmd->add_option("--size", *size, "Pinhole image size WIDTHxHEIGHT (px), e.g. 640x512")->required();
}

void parse_pinhole_flags(double fov_deg, const std::string& size, int* width_px, int* height_px) {
  if (!(fov_deg > 0 && fov_deg < 180))
    c3reg::fail("--fov " + c3reg::number_text(fov_deg) + ": the horizontal field of view must be in (0, 180) degrees");
  int w = 0, h = 0;
  char end = 0;
  if (std::sscanf(size.c_str(), "%dx%d%c", &w, &h, &end) != 2 || w < 1 || h < 1 || w > 65536 || h > 65536)
    c3reg::fail("--size '" + size + "': expected WIDTHxHEIGHT in pixels, e.g. 640x512");
  *width_px = w;
  *height_px = h;
}

}  // namespace c3reg_app
