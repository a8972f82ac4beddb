// `c3reg sweep`: checks every run of a sweep before any starts, makes the synthetic sequences it needs, then runs
// the registrations in parallel (each its own `c3reg register` process and folder) and writes runs.csv, summary.md
// and plots. Restarting skips finished runs; a run only counts as finished once its result folder is complete.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "c3reg/plugin.h"
#include "c3reg/sweep/sweep_spec.h"

namespace c3reg {

struct SweepOptions {
  std::string out_dir;         // runs/, runs.csv, summary.md, plots, sweep.yaml
  std::string data_dir;        // where synthetic sequences are made and found; "" = <out_dir>/sequences
  int jobs = 0;                // runs at once; 0 = one per core
  int threads_per_run = 0;     // 0 = cores / jobs (at least 1)
  std::string program;         // the c3reg executable that runs each registration; "" = this program
  bool dry_run = false;        // check and list the runs, run none
  int max_sequences = 0;       // > 0: only the first N sequences (of the list, or of each synthetic set): the same
                               // runs as the whole sweep's, so finishing it later in the same folder keeps them
};

struct SweepOutcome {
  int runs = 0, finished_before = 0, succeeded = 0, failed = 0;
};

SweepOutcome run_sweep(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                       std::ostream& log);

// Checks the sweep's overrides against the framework and the registry's components without any data: `set:`
// alone, then each axis value, then every cell (an Error names the sweep file's line, the axis and the value).
void check_sweep_overrides(const SweepSpec& spec, const Registry& registry);

}  // namespace c3reg
