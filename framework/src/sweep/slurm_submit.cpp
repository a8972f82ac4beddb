// Submitting a sweep to Slurm: the task lists and batch scripts of a submission, and the three sbatch calls.
#include <yaml-cpp/yaml.h>

#include <ctime>
#include <filesystem>
#include <set>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/machine.h"
#include "c3reg/sweep/slurm.h"
#include "c3reg/sweep/sweep_report.h"
#include "c3reg/synth/synth_set.h"
#include "slurm_commands.h"

namespace c3reg {

namespace fs = std::filesystem;
using slurm::shell_quote;

namespace {

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

// A synthetic sequence to make: sequence `index` of the set of cell `cell` (in sweep_cells order).
struct SequenceTask {
  std::size_t cell = 0;
  int index = 0;
};

// The missing sequences of the sweep's synthetic sets, each once (cells that share a set share its sequences).
std::vector<SequenceTask> missing_sequences(const SweepSpec& spec, const SweepOptions& options,
                                            const std::string& data_dir) {
  std::vector<SequenceTask> tasks;
  if (!spec.synthetic) return tasks;
  const auto cells = sweep_cells(spec);
  std::set<std::string> seen;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    synth::SynthSetSettings s = cell_synth_settings(spec, cells[c]);
    if (options.max_sequences > 0) s.count = std::min(s.count, options.max_sequences);
    for (int i = 0; i < s.count; ++i) {
      const std::string dir = synth::synth_set_sequence_dir(data_dir, s, i);
      if (!seen.insert(dir).second || path_exists(join_path(dir, "gt.yaml"))) continue;
      tasks.push_back({c, i});
    }
  }
  return tasks;
}

// The command every task runs: this program's sweep, on the same sweep file, folder and data, by absolute paths.
std::vector<std::string> task_command(const SweepSpec& spec, const SweepOptions& options, const std::string& data_dir) {
  const std::string program = options.program.empty() ? fs::canonical("/proc/self/exe").string() : absolute(options.program);
  std::vector<std::string> argv = {program, "sweep", absolute(spec.path), "--out", absolute(options.out_dir), "--data",
                                   absolute(data_dir)};
  if (spec.quick) argv.push_back("--quick");
  if (options.max_sequences > 0) argv.insert(argv.end(), {"--max-sequences", std::to_string(options.max_sequences)});
  for (const auto& p : options.plugin_paths) argv.insert(argv.end(), {"--plugin-path", absolute(p)});
  return argv;
}

struct BatchJob {
  std::string kind;         // sequences, runs, merge
  std::string what;         // for the script's comment
  int array_size = 0;       // 0: not an array
  int cpus = 1;
  std::string list_file;    // the task list the tasks index ("" for the merge)
  std::string script_path;
};

std::string batch_script(const SweepSpec& spec, const SweepOptions& options, const SlurmOptions& slurm,
                         const std::string& data_dir, int submission, const BatchJob& job) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# c3reg sweep " << spec.name << ", submission " << submission << ": " << job.what << ".\n"
    << "# Written by `c3reg sweep --slurm`; the sweep folder, its sequences and the program must be on a filesystem\n"
    << "# every node shares.\n"
    << "#SBATCH --job-name=" << file_safe("c3reg-" + spec.name + "-" + job.kind) << "\n"
    << "#SBATCH --output=" << join_path(absolute(slurm::logs_dir(options.out_dir)),
                                         job.kind + (job.array_size > 0 ? "-%A_%a.out" : "-%j.out"))
    << "\n"
    << "#SBATCH --cpus-per-task=" << job.cpus << "\n";
  if (job.array_size > 0) {
    s << "#SBATCH --array=0-" << job.array_size - 1;
    if (slurm.array_limit > 0) s << "%" << slurm.array_limit;
    s << "\n";
  }
  if (!slurm.partition.empty()) s << "#SBATCH --partition=" << slurm.partition << "\n";
  if (!slurm.time_limit.empty() && job.kind != "merge") s << "#SBATCH --time=" << slurm.time_limit << "\n";
  s << "exec";
  for (const auto& a : task_command(spec, options, data_dir)) s << " " << shell_quote(a);
  if (job.kind != "merge") s << " --threads-per-run " << job.cpus;
  s << " --slurm-task " << (job.kind == "sequences" ? "sequence" : job.kind == "runs" ? "run" : "merge");
  if (!job.list_file.empty()) s << " --slurm-list " << shell_quote(absolute(job.list_file));
  if (job.array_size > 0) s << " --task-index \"$SLURM_ARRAY_TASK_ID\"";
  s << "\n";
  return s.str();
}

std::vector<std::string> sbatch_argv(const SlurmOptions& slurm, const std::string& dependency,
                                     const std::string& script) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  // Without --kill-on-invalid-dep a job whose dependency failed waits in the queue for ever.
  if (!dependency.empty()) argv.insert(argv.end(), {"--dependency=" + dependency, "--kill-on-invalid-dep=yes"});
  argv.insert(argv.end(), slurm.sbatch_args.begin(), slurm.sbatch_args.end());
  argv.push_back(script);
  return argv;
}

std::string argv_text(const std::vector<std::string>& argv) {
  std::string text;
  for (const auto& a : argv) text += (text.empty() ? "" : " ") + shell_quote(a);
  return text;
}

// sbatch --parsable prints "JOBID" or "JOBID;CLUSTER".
std::string submit(const std::vector<std::string>& argv, const std::string& kind) {
  const slurm::CommandResult r = slurm::run_command(argv);
  std::string out = r.output;
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r' || out.back() == ' ')) out.pop_back();
  const std::string id = out.substr(0, out.find(';'));
  const bool numeric = !id.empty() && id.find_first_not_of("0123456789") == std::string::npos;
  if (r.status != 0 || !numeric)
    fail("sbatch refused the " + kind + " job (exit " + std::to_string(r.status) + "): " +
         (out.empty() ? std::string("no output") : out));
  return id;
}

}  // namespace

SweepOutcome submit_sweep_to_slurm(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                                   const SlurmOptions& slurm, std::ostream& log) {
  if (slurm.cpus_per_task < 1) fail("sweep --slurm: --cpus-per-task " + std::to_string(slurm.cpus_per_task) + " must be >= 1");
  SweepPlan plan = plan_sweep(spec, registry, options, SweepSequences::List, log);
  const std::vector<SequenceTask> sequences = missing_sequences(spec, options, plan.data_dir);
  SweepOutcome outcome;
  outcome.runs = static_cast<int>(plan.runs.size());
  outcome.finished_before = plan.finished_before;

  // One submission at a time: a second one beside a running one would run the same registrations twice.
  YAML::Node submissions;
  const std::string submissions_path = slurm::submissions_file(options.out_dir);
  if (path_exists(submissions_path)) submissions = load_yaml_file(submissions_path, "Slurm submission record");
  if (!options.dry_run && submissions.IsSequence() && submissions.size() > 0) {
    const YAML::Node last = submissions[submissions.size() - 1];
    std::set<std::string> ours;
    for (const char* key : {"sequences_job", "runs_job", "merge_job"})
      if (last[key] && !last[key].Scalar().empty()) ours.insert(last[key].Scalar());
    int queued = 0;
    for (const auto& t : slurm::queued_tasks()) queued += ours.count(t.job_id) ? 1 : 0;
    if (queued > 0)
      fail("sweep --slurm: " + std::to_string(queued) + " task(s) of submission " + last["submission"].Scalar() +
           " (jobs " + [&] {
             std::string ids;
             for (const auto& id : ours) ids += (ids.empty() ? "" : ", ") + id;
             return ids;
           }() + ") are still queued or running; wait for them (c3reg sweep " + options.out_dir +
           " --status) or scancel them, then submit again");
  }
  const int submission = submissions.IsSequence() ? static_cast<int>(submissions.size()) + 1 : 1;

  log << "c3reg sweep " << spec.name << (spec.quick ? " (quick profile)" : "")
      << (options.max_sequences > 0 ? " (first " + std::to_string(options.max_sequences) + " sequences)" : "") << ": "
      << plan.runs.size() << " runs (" << plan.finished_before << " finished before); submission " << submission
      << " to Slurm: " << sequences.size() << " sequence task" << (sequences.size() == 1 ? "" : "s") << ", "
      << plan.pending.size() << " registration task" << (plan.pending.size() == 1 ? "" : "s") << " ("
      << slurm.cpus_per_task << " CPU" << (slurm.cpus_per_task == 1 ? "" : "s") << " each), then the merge\n";
  if (plan.pending.empty()) {
    log << "every run has a result: nothing to submit (runs.csv and summary.md are up to date once the last merge "
           "ran; c3reg sweep " << options.out_dir << " --status)\n";
    return outcome;
  }

  const std::string dir = slurm::submission_dir(options.out_dir, submission);
  BatchJob sequence_job{"sequences", "make the missing synthetic sequences, one a task", static_cast<int>(sequences.size()),
                        slurm.cpus_per_task, join_path(dir, "sequences.txt"), join_path(dir, "sequences.sbatch")};
  BatchJob runs_job{"runs", "the registrations without a result, one a task", static_cast<int>(plan.pending.size()),
                    slurm.cpus_per_task, join_path(dir, "runs.txt"), join_path(dir, "runs.sbatch")};
  BatchJob merge_job{"merge", "runs.csv, summary.md and the plots, after every registration task ended", 0, 1, "",
                     join_path(dir, "merge.sbatch")};
  // Slurm's default MaxArraySize is 1001 (indices 0-1000).
  for (const BatchJob* job : {&sequence_job, &runs_job})
    if (job->array_size > 1001)
      fail("sweep --slurm: " + std::to_string(job->array_size) + " " + job->kind + " tasks are more than one job array "
           "holds under Slurm's default MaxArraySize (1001); submit part of the sweep with --max-sequences");

  std::string sequence_list, run_list, all_runs;
  for (const auto& t : sequences) sequence_list += std::to_string(t.cell) + " " + std::to_string(t.index) + "\n";
  for (std::size_t i : plan.pending) run_list += plan.runs[i].id + "\n";
  for (const auto& run : plan.runs) all_runs += run.id + "\n";
  std::vector<const BatchJob*> jobs;
  if (!sequences.empty()) jobs.push_back(&sequence_job);
  jobs.push_back(&runs_job);
  jobs.push_back(&merge_job);

  if (options.dry_run) {
    for (const BatchJob* job : jobs) {
      log << "--- " << job->script_path << "\n" << batch_script(spec, options, slurm, plan.data_dir, submission, *job);
      const std::string dependency = job == &runs_job && !sequences.empty() ? "afterok:<sequences job>"
                                     : job == &merge_job                    ? "afterany:<runs job>"
                                                                            : "";
      log << "--- submitted with: " << argv_text(sbatch_argv(slurm, dependency, job->script_path)) << "\n";
    }
    log << "nothing was submitted or written\n";
    return outcome;
  }

  write_sweep_record(spec, options, plan, slurm.array_limit, slurm.cpus_per_task);
  make_dirs(dir);
  make_dirs(slurm::logs_dir(options.out_dir));
  write_file_atomically(runs_job.list_file, run_list);
  if (!sequences.empty()) write_file_atomically(sequence_job.list_file, sequence_list);
  write_file_atomically(slurm::all_runs_file(options.out_dir), all_runs);
  for (const BatchJob* job : jobs)
    write_file_atomically(job->script_path, batch_script(spec, options, slurm, plan.data_dir, submission, *job));
  write_file_atomically(join_path(options.out_dir, "runs.csv"), runs_csv(spec, plan.records));

  std::vector<std::string> submitted;  // cancelled again if a later sbatch refuses its job
  auto submit_or_cancel = [&](const std::vector<std::string>& argv, const std::string& kind) {
    try {
      submitted.push_back(submit(argv, kind));
      return submitted.back();
    } catch (const Error&) {
      if (!submitted.empty()) {
        std::vector<std::string> cancel = {"scancel"};
        cancel.insert(cancel.end(), submitted.begin(), submitted.end());
        slurm::run_command(cancel);
      }
      throw;
    }
  };
  std::string sequences_id;
  if (!sequences.empty()) sequences_id = submit_or_cancel(sbatch_argv(slurm, "", sequence_job.script_path), "sequences");
  const std::string runs_id = submit_or_cancel(
      sbatch_argv(slurm, sequences_id.empty() ? "" : "afterok:" + sequences_id, runs_job.script_path), "registrations");
  const std::string merge_id = submit_or_cancel(sbatch_argv(slurm, "afterany:" + runs_id, merge_job.script_path), "merge");

  YAML::Node entry;
  entry["submission"] = submission;
  entry["date_utc"] = utc_timestamp();
  entry["submitted_unix_s"] = static_cast<long>(std::time(nullptr));
  entry["sequences_job"] = sequences_id;
  entry["runs_job"] = runs_id;
  entry["merge_job"] = merge_id;
  entry["sequence_tasks"] = static_cast<int>(sequences.size());
  entry["run_tasks"] = static_cast<int>(plan.pending.size());
  entry["cpus_per_task"] = slurm.cpus_per_task;
  entry["partition"] = slurm.partition;
  entry["time_limit"] = slurm.time_limit;
  entry["folder"] = dir;
  if (!submissions.IsSequence()) submissions = YAML::Node(YAML::NodeType::Sequence);
  submissions.push_back(entry);
  write_file_atomically(submissions_path, "# c3reg sweep --slurm: each submission's jobs, newest last.\n" + yaml_text(submissions));

  log << "submitted: " << (sequences_id.empty() ? "" : "sequences job " + sequences_id + ", ") << "registrations job "
      << runs_id << " (an array of " << plan.pending.size() << (sequences_id.empty() ? "" : ", after the sequences")
      << "), merge job " << merge_id << " (after every registration task)\n"
      << "follow it with: c3reg sweep " << options.out_dir << " --status\n";
  return outcome;
}

}  // namespace c3reg
