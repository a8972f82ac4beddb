// `c3reg sweep SWEEP.yaml`: an ablation grid of registrations, with runs.csv, summary.md and plots; here, or
// submitted to a Slurm cluster (--slurm), and `c3reg sweep DIR --status` for how far either is.
#include <iostream>

#include "c3reg/sweep/slurm.h"
#include "c3reg/sweep/sweep_runner.h"
#include "commands.h"
#include "common_flags.h"

namespace c3reg_app {

void add_sweep_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("sweep", "Run a grid of registrations (axes x sequences x seeds) and tabulate and plot the errors");
  cmd->footer(
      "With --slurm the sweep is submitted to a Slurm cluster instead: an array job makes the missing sequences, an "
      "array of registrations (one a task) follows it, and a merge job writes runs.csv, summary.md and the plots. "
      "The output folder, the sequences and this program must be on a filesystem every node shares. Submitting "
      "again submits only the runs without a result; 'c3reg sweep OUT --status' shows how far it is.");
  struct Args {
    std::string sweep;
    bool quick = false, slurm = false, status = false;
    c3reg::SweepOptions options;
    c3reg::SlurmOptions slurm_options;
    std::string task_kind, task_list;
    int task_index = -1;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("sweep", args->sweep, "Sweep file (YAML): sequences, set, axes, seeds, plots; with --status, the "
                                        "sweep's output folder")->required();
  auto* out = cmd->add_option("--out", args->options.out_dir, "Output folder (runs/, runs.csv, summary.md, plots)");
  cmd->add_option("--data", args->options.data_dir, "Folder of the synthetic sequences (default: OUT/sequences); "
                                                    "sweeps that share it share their sequences");
  cmd->add_flag("--quick", args->quick, "Use the sweep file's quick profile (fewer, smaller sequences)");
  auto* jobs = cmd->add_option("--jobs", args->options.jobs, "Registrations at once (default: one per core)")
                   ->check(CLI::Range(1, 1024));
  cmd->add_option("--threads-per-run", args->options.threads_per_run, "Threads of each registration (default: cores / jobs)")
      ->check(CLI::Range(1, 1024));
  cmd->add_option("--max-sequences", args->options.max_sequences,
                  "Only the first N sequences (a partial run; the same runs as the whole sweep's)")
      ->check(CLI::Range(1, 100000));
  add_dry_run_flag(cmd, &args->options.dry_run);
  add_plugin_path_flag(cmd, &args->options.plugin_paths);

  auto* slurm = cmd->add_flag("--slurm", args->slurm, "Submit the sweep to Slurm (sbatch) instead of running it here");
  const std::string group = "Slurm (with --slurm)";
  cmd->add_option("--partition", args->slurm_options.partition, "Partition of every job (default: the cluster's)")
      ->group(group)->needs(slurm);
  cmd->add_option("--time", args->slurm_options.time_limit, "Time limit of each task, as sbatch --time takes it "
                                                            "(e.g. 2:00:00; default: the partition's)")
      ->group(group)->needs(slurm);
  cmd->add_option("--cpus-per-task", args->slurm_options.cpus_per_task, "CPUs of each task, the registration's threads")
      ->default_val(2)->check(CLI::Range(1, 1024))->group(group)->needs(slurm);
  cmd->add_option("--array-limit", args->slurm_options.array_limit, "Tasks of an array running at once (default: no limit)")
      ->check(CLI::Range(1, 100000))->group(group)->needs(slurm);
  cmd->add_option("--sbatch-arg", args->slurm_options.sbatch_args, "An argument for every sbatch call, given with '=' "
                                                                  "(repeatable), e.g. --sbatch-arg=--account=lab")
      ->group(group)->needs(slurm);
  auto* status = cmd->add_flag("--status", args->status,
                               "Show the runs done, running, queued, failed and missing of the sweep folder SWEEP (a "
                               "local sweep's or a Slurm submission's), and exit");
  status->excludes(slurm)->excludes(out)->excludes(jobs);
  // What the batch scripts of a Slurm submission call; not for people.
  cmd->add_option("--slurm-task", args->task_kind)->group("")->check(CLI::IsMember({"sequence", "run", "merge"}));
  cmd->add_option("--slurm-list", args->task_list)->group("");
  cmd->add_option("--task-index", args->task_index)->group("")->check(CLI::Range(0, 1000000));
  cmd->callback([action, args]() {
    if (!args->status && args->options.out_dir.empty()) throw CLI::RequiredError("--out");
    *action = [args]() {
      if (args->status) {
        c3reg::print_sweep_status(args->sweep, std::cout);
        return 0;
      }
      c3reg::SweepSpec spec = c3reg::load_sweep_spec(args->sweep, args->quick);
      c3reg::Registry& registry = loaded_registry(args->options.plugin_paths);
      if (!args->task_kind.empty())
        return c3reg::run_slurm_task(spec, registry, args->options, args->task_kind, args->task_list, args->task_index,
                                     std::cout);
      if (args->slurm) {
        c3reg::submit_sweep_to_slurm(spec, registry, args->options, args->slurm_options, std::cout);
        return 0;
      }
      c3reg::SweepOutcome outcome = c3reg::run_sweep(spec, registry, args->options, std::cout);
      if (outcome.failed > 0) {
        std::cerr << "c3reg sweep: " << outcome.failed << " of " << outcome.runs << " runs failed (see runs.csv)\n";
        return 1;
      }
      return 0;
    };
  });
}

}  // namespace c3reg_app
