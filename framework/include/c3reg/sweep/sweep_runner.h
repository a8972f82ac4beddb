// `c3reg sweep`: checks every run of a sweep before any starts, makes the synthetic sequences it needs, then runs
// the registrations in parallel (each its own `c3reg register` process and folder) and writes runs.csv, summary.md
// and plots. Restarting skips finished runs; a run only counts as finished once its result folder is complete.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "c3reg/plugin.h"
#include "c3reg/sweep/sweep_report.h"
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
  std::vector<std::string> plugin_paths;  // --plugin-path folders, passed on to every registration
};

struct SweepOutcome {
  int runs = 0, finished_before = 0, succeeded = 0, failed = 0;
};

SweepOutcome run_sweep(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                       std::ostream& log);

// The runs of a sweep matched against its output folder: finished runs are read from their result.yaml, the rest
// are pending. Shared by the local runner and the Slurm submission, its tasks and --status.
struct SweepPlan {
  std::string data_dir, runs_dir;
  std::vector<SweepRun> runs;
  std::vector<RunRecord> records;    // one per run: records[i].run points into runs
  std::vector<std::size_t> pending;  // runs without a result.yaml (never run, failed or interrupted)
  int finished_before = 0;
  SweepPlan() = default;
  SweepPlan(SweepPlan&&) = default;  // a vector's move keeps its elements where they are, so records stay valid
  SweepPlan(const SweepPlan&) = delete;
  SweepPlan& operator=(const SweepPlan&) = delete;
};
enum class SweepSequences {
  Make,  // make the synthetic sequences that are missing, and check every run against its sequence
  List,  // only name them; check the runs whose sequence exists (a dry run, a submission, a Slurm task)
};
// Error when OUT holds another sweep or files of somebody else's, or a run's record disagrees with this sweep's.
SweepPlan plan_sweep(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                     SweepSequences sequences, std::ostream& log);

// One registration of the sweep in a process of its own, its output in runs/<id>/register.log, with `threads`
// threads; `slot` (0..255) names it for an interrupt. Fills *record from result.yaml and returns "", or returns why
// it failed ("exit 1: <its error line>").
std::string run_sweep_registration(const SweepPlan& plan, const SweepOptions& options, std::size_t run_index,
                                   int threads, int slot, RunRecord* record);

// sweep.yaml (the sweep as run, and where) and the output marker; jobs and threads as run.
void write_sweep_record(const SweepSpec& spec, const SweepOptions& options, const SweepPlan& plan, int jobs,
                        int threads_per_run);
// runs.csv, the plots and summary.md from the records; slurm_submission > 0 for the merge of that submission.
void write_sweep_results(const SweepSpec& spec, const SweepOptions& options, const std::vector<RunRecord>& records,
                         int jobs, int threads_per_run, double wall_time_s, std::ostream& log,
                         int slurm_submission = 0);

// Checks the sweep's overrides against the framework and the registry's components without any data: `set:`
// alone, then each axis value, then every cell (an Error names the sweep file's line, the axis and the value).
void check_sweep_overrides(const SweepSpec& spec, const Registry& registry);

}  // namespace c3reg
