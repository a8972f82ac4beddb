// The work of a Slurm submission's tasks (make a sequence, run a registration, merge), as its batch scripts run it.
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/sweep/slurm.h"
#include "c3reg/sweep/sweep_report.h"
#include "c3reg/synth/synth_set.h"
#include "slurm_commands.h"

namespace c3reg {

namespace {

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// Entry `index` of a task list, or an Error saying which list and how long it is.
std::string list_entry(const std::string& list_file, int index) {
  const std::vector<std::string> lines = slurm::read_lines(list_file);
  if (index < 0 || static_cast<std::size_t>(index) >= lines.size())
    fail(list_file + ": task index " + std::to_string(index) + " is not one of its " + std::to_string(lines.size()) +
         " entries");
  return lines[static_cast<std::size_t>(index)];
}

int make_sequence_task(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                       const std::string& list_file, int index, std::ostream& log) {
  const std::string entry = list_entry(list_file, index);
  std::istringstream in(entry);
  std::size_t cell = 0;
  int i = 0;
  const auto cells = sweep_cells(spec);
  if (!(in >> cell >> i) || cell >= cells.size())
    fail(list_file + ":" + std::to_string(index + 1) + ": expected 'CELL SEQUENCE' of this sweep, found '" + entry + "'");
  synth::SynthSetSettings s = cell_synth_settings(spec, cells[cell]);
  if (options.max_sequences > 0) s.count = std::min(s.count, options.max_sequences);
  const std::string data_dir = options.data_dir.empty() ? join_path(options.out_dir, "sequences") : options.data_dir;
  log << "made " << synth::make_synth_sequence(data_dir, s, i, registry, log) << "\n";
  return 0;
}

// Where the Slurm log of this array task is (the batch script's --output pattern runs-%A_%a.out).
std::string own_slurm_log(const std::string& out_dir) {
  return join_path(slurm::logs_dir(out_dir), "runs-" + env_or("SLURM_ARRAY_JOB_ID", "?") + "_" +
                                                 env_or("SLURM_ARRAY_TASK_ID", "?") + ".out");
}

int registration_task(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                      const std::string& list_file, int index, std::ostream& log) {
  const std::string id = list_entry(list_file, index);
  std::ostringstream quiet;
  SweepPlan plan = plan_sweep(spec, registry, options, SweepSequences::List, quiet);
  std::size_t r = 0;
  while (r < plan.runs.size() && plan.runs[r].id != id) ++r;
  if (r == plan.runs.size())
    fail(list_file + ":" + std::to_string(index + 1) + ": '" + id + "' is not a run of the sweep " + spec.path +
         " any more (was the sweep file changed after it was submitted?)");
  const std::string run_dir = join_path(plan.runs_dir, id);
  const std::string record_path = slurm::task_record_file(run_dir);
  if (plan.records[r].status == RunRecord::Status::Succeeded) {
    log << id << ": finished before, not run again\n";
    return 0;
  }
  if (!path_exists(plan.runs[r].sequence_config))
    fail("run " + id + ": no sequence config " + plan.runs[r].sequence_config + " (did the sequence job fail?)");
  std::filesystem::remove(record_path);
  const int threads = options.threads_per_run > 0 ? options.threads_per_run
                                                  : std::max(1, std::atoi(env_or("SLURM_CPUS_PER_TASK", "1").c_str()));
  RunRecord record;
  record.run = &plan.runs[r];
  const std::string error = run_sweep_registration(plan, options, r, threads, 0, &record);
  if (error.empty()) {
    log << id << ": " << (record.has_errors ? number_text(record.rotation_error_deg, 3) + " deg, " +
                                                  number_text(record.translation_error_mm, 3) + " mm"
                                            : std::string("done"))
        << ", " << number_text(record.wall_time_s, 3) << " s\n";
    return 0;
  }
  // What the merge puts in runs.csv: why, where and the logs to read.
  YAML::Node failure;
  failure["run"] = id;
  failure["reason"] = error;
  failure["task"] = env_or("SLURM_ARRAY_JOB_ID", "?") + "_" + env_or("SLURM_ARRAY_TASK_ID", "?");
  failure["node"] = env_or("SLURMD_NODENAME", "?");
  failure["register_log"] = join_path(run_dir, "register.log");
  failure["slurm_log"] = own_slurm_log(options.out_dir);
  write_file_atomically(record_path, "# c3reg sweep --slurm: why this run's task failed (the merge copies it into "
                                     "runs.csv).\n" + yaml_text(failure));
  log << id << ": FAILED (" << error << ")\n";
  return 1;
}

int merge_task(const SweepSpec& spec, const Registry& registry, const SweepOptions& options, std::ostream& log) {
  std::ostringstream quiet;
  SweepPlan plan = plan_sweep(spec, registry, options, SweepSequences::List, quiet);
  const YAML::Node last = slurm::newest_submission(options.out_dir);
  // Which array task ran each run of the newest submission, to name the Slurm log of one that left no record.
  std::vector<std::string> submitted;
  if (last["folder"]) submitted = slurm::read_lines(join_path(last["folder"].Scalar(), "runs.txt"));
  const std::string runs_job = last["runs_job"] ? last["runs_job"].Scalar() : "?";
  int failed = 0;
  for (std::size_t i : plan.pending) {
    RunRecord& rec = plan.records[i];
    const std::string run_dir = join_path(plan.runs_dir, rec.run->id);
    rec.status = RunRecord::Status::Failed;
    ++failed;
    const std::string record_path = slurm::task_record_file(run_dir);
    if (path_exists(record_path)) {
      rec.message = slurm::task_failure_text(record_path);
      continue;
    }
    std::size_t k = 0;
    while (k < submitted.size() && submitted[k] != rec.run->id) ++k;
    rec.message = k < submitted.size()
                      ? "no result and no exit record: task " + runs_job + "_" + std::to_string(k) +
                            " was stopped or never started (Slurm time limit, scancel, a node failure, or a failed "
                            "sequence job); Slurm log: " +
                            join_path(slurm::logs_dir(options.out_dir), "runs-" + runs_job + "_" + std::to_string(k) + ".out")
                      : "not submitted: no task of the newest submission runs it";
  }
  const double wall_s =
      last["submitted_unix_s"] ? static_cast<double>(std::time(nullptr) - last["submitted_unix_s"].as<long>(0)) : 0;
  write_sweep_results(spec, options, plan.records, 0, last["cpus_per_task"] ? last["cpus_per_task"].as<int>(1) : 1,
                      wall_s, log, last["submission"] ? last["submission"].as<int>(1) : 1);
  if (failed > 0) log << failed << " of " << plan.runs.size() << " runs have no result (see runs.csv)\n";
  return 0;
}

}  // namespace

int run_slurm_task(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                   const std::string& kind, const std::string& list_file, int task_index, std::ostream& log) {
  if (kind == "sequence") return make_sequence_task(spec, registry, options, list_file, task_index, log);
  if (kind == "run") return registration_task(spec, registry, options, list_file, task_index, log);
  if (kind == "merge") return merge_task(spec, registry, options, log);
  fail("sweep: unknown Slurm task '" + kind + "': expected sequence, run or merge");
}

}  // namespace c3reg
