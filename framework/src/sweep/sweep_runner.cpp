// Planning, checking and running a sweep's registrations.
#include "c3reg/sweep/sweep_runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/interrupt.h"
#include "c3reg/machine.h"
#include "c3reg/output_folder.h"
#include "c3reg/recording/sequence_config.h"
#include "c3reg/run_config.h"
#include "c3reg/sweep/sweep_report.h"
#include "c3reg/version.h"

extern char** environ;

namespace c3reg {

namespace {

using Clock = std::chrono::steady_clock;

// Children of the sweep, so an interrupted sweep stops them too (each then removes its own staging folder).
constexpr int kMaxChildren = 256;
volatile sig_atomic_t g_children[kMaxChildren];

// Run in the signal handler (interrupt.h), so only kill(2).
void stop_children() {
  for (int i = 0; i < kMaxChildren; ++i)
    if (g_children[i] > 0) kill(static_cast<pid_t>(g_children[i]), SIGTERM);
}

// The program to run each registration with: this very executable, through /proc/self/exe, which still runs the
// binary this sweep started from when a rebuild has replaced the file on disk (the path would then name a new,
// perhaps different, program, or none while the linker writes it).
std::string self_program() {
  if (access("/proc/self/exe", X_OK) != 0)
    fail("sweep: cannot run this program again through /proc/self/exe, to run the registrations with");
  return "/proc/self/exe";
}

// One override of a sweep and where in the sweep file it was written.
struct SweepOverride {
  std::string key, value, where;
};

// The overrides as one config whose messages name the sweep file's line of each key, not a --set nobody typed.
Config override_config(const SweepSpec& spec, const std::vector<SweepOverride>& overrides) {
  Config config = Config::from_string("{}", spec.path);
  for (const auto& o : overrides) {
    config.apply_override(o.key + "=" + o.value);
    config.set_origin(o.key, o.where);
  }
  return config;
}

void add_overrides(const AxisValue& value, std::vector<SweepOverride>* out) {
  for (const auto& [k, v] : value.overrides) out->push_back({k, v, value.where});
}

std::string last_error_line(const std::string& log_path) {
  std::ifstream in(log_path);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
    if (line.find("error") != std::string::npos) error = line;
  }
  return error.empty() ? last : error;
}

// One `c3reg register` in its own process: its output goes to LOG; returns the exit status (128 + signal).
int run_child(const std::vector<std::string>& argv, const std::string& log_path, int slot) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) fail("sweep: cannot start " + argv[0] + ": " + std::strerror(rc));
  g_children[slot] = pid;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  g_children[slot] = 0;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

YAML::Node run_yaml(const SweepRun& run) {
  YAML::Node n;
  n["id"] = run.id;
  n["cell"] = run.cell_label;
  n["sequence_config"] = run.sequence_config;
  n["seed"] = run.seed;
  for (const auto& o : run.overrides) n["overrides"].push_back(o);
  return n;
}

}  // namespace

void check_sweep_overrides(const SweepSpec& spec, const Registry& registry) {
  std::vector<SweepOverride> base;
  for (const auto& [k, v] : spec.overrides) {
    const auto where = spec.override_where.find(k);
    base.push_back({k, v, where == spec.override_where.end() ? spec.path + ": set: " + k : where->second});
  }
  resolve_run_config(override_config(spec, base), registry);  // its Error names the line of the key at fault
  // Each value alone first, so an error names the axis and value at fault rather than a whole cell.
  for (const auto& axis : spec.axes)
    for (const auto& value : axis.values) {
      std::vector<SweepOverride> overrides = base;
      add_overrides(value, &overrides);
      try {
        resolve_run_config(override_config(spec, overrides), registry);
      } catch (const Error& e) {
        fail(std::string(e.what()) + " (axis '" + axis.name + "', value '" + value.label + "')");
      }
    }
  for (const auto& cell : sweep_cells(spec)) {
    std::vector<SweepOverride> overrides = base;
    for (std::size_t a = 0; a < cell.size(); ++a) add_overrides(spec.axes[a].values[cell[a]], &overrides);
    try {
      resolve_run_config(override_config(spec, overrides), registry);
    } catch (const Error& e) {
      fail(spec.path + ": cell '" + cell_label(spec, cell) + "': " + e.what());
    }
  }
}

SweepPlan plan_sweep(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                     SweepSequences sequences, std::ostream& log) {
  if (options.out_dir.empty()) fail("sweep: no output folder (--out)");
  check_sweep_overrides(spec, registry);
  // A folder is a sweep's own or new: never write runs.csv and summaries over somebody's files, nor its inputs.
  std::vector<std::string> inputs = spec.sequence_configs;
  inputs.push_back(spec.path);
  refuse_output_over_inputs(options.out_dir, inputs);
  if (path_exists(options.out_dir)) {
    const std::string record = join_path(options.out_dir, "sweep.yaml");
    if (path_exists(record)) {
      const YAML::Node old = load_yaml_file(record, "sweep record");
      const std::string old_name = old["spec"] && old["spec"]["name"] ? old["spec"]["name"].Scalar() : "";
      if (old_name != spec.name)
        fail(options.out_dir + ": holds the sweep '" + old_name + "', not '" + spec.name + "'; use another --out");
    } else if (!std::filesystem::is_empty(options.out_dir)) {
      fail(options.out_dir + ": exists and is not a sweep's folder (no sweep.yaml); use a new or empty --out");
    }
  }

  // The sequences: a list of configs, or the synthetic set of each cell (made once, shared between cells).
  SweepPlan plan;
  plan.data_dir = options.data_dir.empty() ? join_path(options.out_dir, "sequences") : options.data_dir;
  plan.runs_dir = join_path(options.out_dir, "runs");
  const bool make = sequences == SweepSequences::Make && !options.dry_run;
  std::map<std::string, std::vector<std::string>> made;
  auto configs_of = [&](const std::vector<std::size_t>& cell) {
    if (!spec.synthetic) {
      std::vector<std::string> configs = spec.sequence_configs;
      if (options.max_sequences > 0 && configs.size() > static_cast<std::size_t>(options.max_sequences))
        configs.resize(static_cast<std::size_t>(options.max_sequences));
      return configs;
    }
    synth::SynthSetSettings s = cell_synth_settings(spec, cell);
    if (options.max_sequences > 0) s.count = std::min(s.count, options.max_sequences);
    const std::string key = synth::synth_set_sequence_dir(plan.data_dir, s, 0);
    auto it = made.find(key);
    if (it != made.end()) return it->second;
    std::vector<std::string> configs;
    if (make) {
      configs = synth::make_synth_set(plan.data_dir, s, registry, log);
    } else {
      for (int i = 0; i < s.count; ++i)
        configs.push_back(join_path(synth::synth_set_sequence_dir(plan.data_dir, s, i), "config.yaml"));
    }
    made[key] = configs;
    return configs;
  };
  plan.runs = expand_sweep(spec, configs_of);

  // Every run's whole config is checked against its sequence before the first starts (with List, those whose
  // sequence is there yet; the rest are checked by the task that runs them).
  plan.records.resize(plan.runs.size());
  for (std::size_t i = 0; i < plan.runs.size(); ++i) {
    plan.records[i].run = &plan.runs[i];
    const SweepRun& run = plan.runs[i];
    if (!options.dry_run && (make || path_exists(run.sequence_config))) {
      if (!path_exists(run.sequence_config)) fail("sweep: run " + run.id + ": no sequence config " + run.sequence_config);
      try {
        resolve_run_config(load_sequence_config(run.sequence_config, run.overrides), registry);
      } catch (const Error& e) {
        fail("sweep: run " + run.id + " (" + run.sequence_config + "): " + e.what());
      }
    }
    const std::string dir = join_path(plan.runs_dir, run.id);
    const std::string recorded = join_path(dir, "run.yaml");
    if (path_exists(recorded)) {
      const YAML::Node old = load_yaml_file(recorded, "run record");
      if (yaml_text(old) != yaml_text(run_yaml(run)))
        fail("sweep: " + recorded + " was planned with other settings than this sweep's run of that name; use another "
             "--out, or remove the folder");
    }
    const std::string result = join_path(join_path(dir, "registration"), "result.yaml");
    if (path_exists(result)) {
      read_run_result(result, &plan.records[i]);
      ++plan.finished_before;
    } else {
      plan.pending.push_back(i);
    }
  }
  return plan;
}

std::string run_sweep_registration(const SweepPlan& plan, const SweepOptions& options, std::size_t run_index,
                                   int threads, int slot, RunRecord* record) {
  const SweepRun& run = plan.runs.at(run_index);
  const std::string dir = join_path(plan.runs_dir, run.id);
  const std::string reg = join_path(dir, "registration");
  const std::string log_path = join_path(dir, "register.log");
  const std::string program = options.program.empty() ? self_program() : options.program;
  try {
    make_dirs(dir);
    write_file_atomically(join_path(dir, "run.yaml"), yaml_text(run_yaml(run)));
    std::vector<std::string> argv = {program, "register", run.sequence_config, "--out", reg, "--quiet", "--overwrite"};
    for (const auto& p : options.plugin_paths) argv.insert(argv.end(), {"--plugin-path", p});
    for (const auto& o : run.overrides) argv.insert(argv.end(), {"--set", o});
    argv.insert(argv.end(), {"--set", "threads=" + std::to_string(threads)});
    const int status = run_child(argv, log_path, slot);
    if (status != 0) return "exit " + std::to_string(status) + ": " + last_error_line(log_path);
    read_run_result(join_path(reg, "result.yaml"), record);
    return "";
  } catch (const std::exception& e) {
    return e.what();
  }
}

void write_sweep_record(const SweepSpec& spec, const SweepOptions& options, const SweepPlan& plan, int jobs,
                        int threads_per_run) {
  make_dirs(options.out_dir);
  write_output_marker(options.out_dir);
  YAML::Node record;
  record["sweep_file"] = spec.path;
  record["profile"] = spec.quick ? "quick" : "full";
  record["c3reg_version"] = C3REG_VERSION;
  record["git_commit"] = C3REG_GIT_COMMIT;
  record["date_utc"] = utc_timestamp();
  record["machine"] = machine_summary();
  record["jobs"] = jobs;
  record["threads_per_run"] = threads_per_run;
  record["data_dir"] = plan.data_dir;
  record["max_sequences"] = options.max_sequences;
  record["spec"] = spec.resolved;
  write_file_atomically(join_path(options.out_dir, "sweep.yaml"),
                        "# c3reg sweep record: the sweep file as run (quick profile merged), and where.\n" +
                            yaml_text(record));
}

void write_sweep_results(const SweepSpec& spec, const SweepOptions& options, const std::vector<RunRecord>& records,
                         int jobs, int threads_per_run, double wall_time_s, std::ostream& log,
                         int slurm_submission) {
  SweepRecordInfo info;
  info.date_utc = utc_timestamp();
  info.machine = machine_summary();
  info.version = C3REG_VERSION;
  info.commit = C3REG_GIT_COMMIT;
  info.jobs = jobs;
  info.threads_per_run = threads_per_run;
  info.max_sequences = options.max_sequences;
  info.wall_time_s = wall_time_s;
  info.slurm_submission = slurm_submission;
  int finished = 0, failed = 0;
  for (const auto& r : records) {
    if (r.status == RunRecord::Status::Succeeded) {
      info.run_time_s += r.wall_time_s;
      ++finished;
    }
    if (r.status == RunRecord::Status::Failed) ++failed;
  }
  write_file_atomically(join_path(options.out_dir, "runs.csv"), runs_csv(spec, records));
  const std::vector<std::string> plots = write_sweep_plots(spec, records, options.out_dir);
  write_file_atomically(join_path(options.out_dir, "summary.md"), summary_markdown(spec, records, info, plots));
  log << "wrote " << join_path(options.out_dir, "runs.csv") << ", summary.md and " << plots.size() << " plot"
      << (plots.size() == 1 ? "" : "s") << " (" << finished << " of " << records.size() << " runs finished, " << failed
      << " failed, " << number_text(wall_time_s, 4) << " s)\n";
}

SweepOutcome run_sweep(const SweepSpec& spec, const Registry& registry, const SweepOptions& options,
                       std::ostream& log) {
  const auto t_start = Clock::now();
  SweepPlan plan = plan_sweep(spec, registry, options, SweepSequences::Make, log);
  std::vector<RunRecord>& records = plan.records;
  const std::vector<std::size_t>& pending = plan.pending;
  SweepOutcome outcome;
  outcome.runs = static_cast<int>(plan.runs.size());
  outcome.finished_before = plan.finished_before;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::max(1, std::min({options.jobs > 0 ? options.jobs : cores, kMaxChildren,
                                         static_cast<int>(std::max<std::size_t>(1, pending.size()))}));
  const int threads = options.threads_per_run > 0 ? options.threads_per_run : std::max(1, cores / jobs);
  log << "c3reg sweep " << spec.name << (spec.quick ? " (quick profile)" : "")
      << (options.max_sequences > 0 ? " (first " + std::to_string(options.max_sequences) + " sequences)" : "") << ": "
      << plan.runs.size() << " runs ("
      << outcome.finished_before << " finished before), " << jobs << " at once with " << threads << " thread"
      << (threads > 1 ? "s" : "") << " each\n" << std::flush;
  if (options.dry_run) {
    // What each run would be: `c3reg register CONFIG --set ...`, with the sweep's overrides resolved.
    for (const auto& run : plan.runs) {
      log << "  " << run.id << ": " << run.sequence_config;
      for (const auto& o : run.overrides) log << " --set " << o;
      log << "\n";
    }
    log << "nothing was run or written\n";
    return outcome;
  }
  write_sweep_record(spec, options, plan, jobs, threads);
  std::mutex mutex;
  auto write_csv = [&]() { write_file_atomically(join_path(options.out_dir, "runs.csv"), runs_csv(spec, records)); };
  write_csv();

  set_interrupt_hook(stop_children);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < jobs; ++w)
    workers.emplace_back([&, w]() {
      for (std::size_t p = next++; p < pending.size(); p = next++) {
        RunRecord& rec = records[pending[p]];
        const SweepRun& run = *rec.run;
        const std::string error = run_sweep_registration(plan, options, pending[p], threads, w, &rec);
        std::lock_guard<std::mutex> lock(mutex);
        if (error.empty()) {
          ++outcome.succeeded;
        } else {
          rec.status = RunRecord::Status::Failed;
          rec.message = error;
          ++outcome.failed;
        }
        ++done;
        log << "[" << done << "/" << pending.size() << "] " << run.id << ": "
            << (error.empty() ? (rec.has_errors ? number_text(rec.rotation_error_deg, 3) + " deg, " +
                                                      number_text(rec.translation_error_mm, 3) + " mm"
                                                : std::string("done")) +
                                    ", " + number_text(rec.wall_time_s, 3) + " s"
                              : "FAILED (" + error + ")")
            << "\n" << std::flush;
        try {
          write_csv();
        } catch (const std::exception& e) {
          log << "sweep: cannot write runs.csv: " << e.what() << "\n";
        }
      }
    });
  for (auto& t : workers) t.join();
  set_interrupt_hook(nullptr);

  write_sweep_results(spec, options, records, jobs, threads,
                      std::chrono::duration<double>(Clock::now() - t_start).count(), log);
  return outcome;
}

}  // namespace c3reg
