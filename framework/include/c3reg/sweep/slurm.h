// `c3reg sweep --slurm`: a sweep submitted to a Slurm cluster instead of run here. The submission is three jobs:
//   1. an array making the synthetic sequences that are missing (one a task; none for a list of configs),
//   2. an array of the registrations that have no result yet (one a task), after 1 has succeeded,
//   3. a merge (afterany 2) writing runs.csv, summary.md and the plots, as a local sweep does.
// Every task is this program again (`c3reg sweep SWEEP --out DIR --slurm-task ...`) working in DIR, so DIR, the
// sequences and the program must be on a filesystem every node shares. A task that fails leaves
// runs/<id>/task.yaml (exit code, reason, log paths), which the merge puts into runs.csv; resubmitting submits
// only the runs that have no result.yaml. The folder keeps slurm/submissions.yaml (each submission's job ids) and
// slurm/submit-N/ (its task lists and batch scripts); Slurm's own logs go to slurm/logs/.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "c3reg/plugin.h"
#include "c3reg/sweep/sweep_runner.h"
#include "c3reg/sweep/sweep_spec.h"

namespace c3reg {

struct SlurmOptions {
  std::string partition;                 // sbatch --partition; "" = the cluster's default
  std::string time_limit;                // sbatch --time of each task, e.g. 2:00:00; "" = the partition's default
  int cpus_per_task = 2;                 // each registration's threads (sbatch --cpus-per-task)
  int array_limit = 0;                   // tasks of an array running at once (--array=0-N%limit); 0 = no limit
  std::vector<std::string> sbatch_args;  // added to every sbatch call, e.g. --account=lab or --qos=short
};

// Plans the sweep (the same checks as a local run), writes the batch scripts and submits them; with
// options.dry_run prints the scripts and sbatch commands and writes nothing. Error when an earlier submission's
// jobs are still queued or running, or sbatch refuses a job (its message is given).
SweepOutcome submit_sweep_to_slurm(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                                   const SlurmOptions& slurm, std::ostream& log);

// The work of one task, as the batch scripts call it: "sequence" or "run" (the entry `task_index` of `list_file`),
// or "merge". Returns the exit code (0 done, 1 failed).
int run_slurm_task(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                   const std::string& kind, const std::string& list_file, int task_index, std::ostream& log);

// `c3reg sweep DIR --status`: done, failed, running, queued and missing runs of the sweep in DIR, from its folder
// and, for a Slurm submission, from squeue. Works for local sweeps too (from runs.csv and the folders).
void print_sweep_status(const std::string& out_dir, std::ostream& log);

}  // namespace c3reg
