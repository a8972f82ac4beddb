// The main job: register a sequence to its mesh (keyframes, target edges, coarse-to-fine optimization) and write
// result.yaml, generations.csv and overlays into an output folder that appears whole or not at all.
#pragma once

#include <ostream>
#include <string>

#include "c3reg/run_config.h"

namespace c3reg {

struct RegisterOptions {
  std::string out_dir;     // default: <sequence dir>/registration
  bool overwrite = false;  // replace an existing out_dir (only once the new result is complete)
  bool quiet = false;      // no per-generation progress lines
  bool progress_terminal = false;  // the log is a terminal: one progress line redrawn in place
  bool dry_run = false;    // check the config and the output folder, print the plan; run and write nothing
};

// Returns the final T_world_model. All input is checked (files, sizes, pose-log coverage) before optimizing. With
// options.dry_run it prints the resolved config and the stages that would run, and returns the initial transform.
Eigen::Isometry3d run_registration(const RunConfig& run, const Registry& registry, const RegisterOptions& options,
                                   std::ostream& log);

}  // namespace c3reg
