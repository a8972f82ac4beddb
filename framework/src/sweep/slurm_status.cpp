// `c3reg sweep DIR --status`: how far a sweep is, from its folder and (for a Slurm submission) the queue.
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <map>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/sweep/slurm.h"
#include "slurm_commands.h"

namespace c3reg {

namespace {

// Run ids of a sweep folder: slurm/runs.txt when it was submitted, else the first column of runs.csv.
std::vector<std::string> run_ids(const std::string& out_dir) {
  if (path_exists(slurm::all_runs_file(out_dir))) {
    std::vector<std::string> ids;
    for (const auto& line : slurm::read_lines(slurm::all_runs_file(out_dir)))
      if (!line.empty()) ids.push_back(line);
    return ids;
  }
  const std::string csv = join_path(out_dir, "runs.csv");
  std::ifstream in(csv);
  if (!in) fail(out_dir + ": has no runs.csv yet (the sweep has not planned its runs)");
  std::vector<std::string> ids;
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line))
    if (!line.empty()) ids.push_back(line.substr(0, line.find(',')));  // file_safe ids hold no comma or quote
  return ids;
}

}  // namespace

void print_sweep_status(const std::string& out_dir, std::ostream& log) {
  const std::string record_path = join_path(out_dir, "sweep.yaml");
  if (!path_exists(record_path)) fail(out_dir + ": is not a sweep's folder (no sweep.yaml)");
  const YAML::Node record = load_yaml_file(record_path, "sweep record");
  const std::string name = record["spec"] && record["spec"]["name"] ? record["spec"]["name"].Scalar() : "?";
  const std::vector<std::string> ids = run_ids(out_dir);

  // The newest submission's tasks in the queue, by run id.
  std::map<std::string, std::string> queued;  // run id -> Slurm state
  std::string queue_note;
  const YAML::Node last = slurm::newest_submission(out_dir);
  const bool submitted_to_slurm = last["submission"].IsDefined();
  std::map<std::string, std::string> job_states;  // job id -> a state seen in the queue ("" = not queued)
  if (submitted_to_slurm) {
    const std::vector<std::string> submitted = slurm::read_lines(join_path(last["folder"].Scalar(), "runs.txt"));
    const std::string runs_job = last["runs_job"].as<std::string>("");
    try {
      for (const auto& t : slurm::queued_tasks()) {
        job_states[t.job_id] = t.state;
        if (t.job_id == runs_job && t.array_index >= 0 && static_cast<std::size_t>(t.array_index) < submitted.size())
          queued[submitted[static_cast<std::size_t>(t.array_index)]] = t.state;
      }
    } catch (const Error& e) {
      queue_note = std::string(" (the queue could not be read: ") + e.what() + ")";
    }
  }

  int done = 0, running = 0, waiting = 0, failed = 0, missing = 0;
  std::vector<std::string> failures, missing_ids;
  for (const auto& id : ids) {
    const std::string run_dir = join_path(join_path(out_dir, "runs"), id);
    if (path_exists(join_path(join_path(run_dir, "registration"), "result.yaml"))) {
      ++done;
      continue;
    }
    const auto q = queued.find(id);
    if (q != queued.end()) {
      (q->second == "RUNNING" || q->second == "COMPLETING" ? running : waiting) += 1;
      continue;
    }
    const std::string task_record = slurm::task_record_file(run_dir);
    if (path_exists(task_record)) {
      ++failed;
      failures.push_back(id + ": " + slurm::task_failure_text(task_record));
      continue;
    }
    ++missing;
    missing_ids.push_back(id);
  }
  log << "sweep " << name << " in " << out_dir << ": " << ids.size() << " runs: " << done << " done, " << running
      << " running, " << waiting << " queued, " << failed << " failed, " << missing << " without a result"
      << (submitted_to_slurm ? " and not queued" : "") << queue_note << "\n";
  for (const auto& f : failures) log << "  failed: " << f << "\n";
  const std::size_t shown = std::min<std::size_t>(missing_ids.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) log << "  no result: " << missing_ids[i] << "\n";
  if (missing_ids.size() > shown) log << "  ... and " << missing_ids.size() - shown << " more without a result\n";
  if (submitted_to_slurm) {
    auto job = [&](const char* key, const char* what) {
      const std::string id = last[key].as<std::string>("");
      if (id.empty()) return;
      const auto s = job_states.find(id);
      log << "  " << what << " job " << id << ": "
          << (s != job_states.end() ? s->second : queue_note.empty() ? std::string("ended") : std::string("?")) << "\n";
    };
    log << "Slurm submission " << last["submission"].Scalar() << " (" << last["date_utc"].as<std::string>("?") << "):\n";
    job("sequences_job", "sequences");
    job("runs_job", "registrations");
    job("merge_job", "merge");
    bool ours_queued = false;
    for (const char* key : {"sequences_job", "runs_job", "merge_job"})
      ours_queued = ours_queued || job_states.count(last[key].as<std::string>("")) > 0;
    if (failed + missing > 0 && !ours_queued && queue_note.empty())
      log << "resubmit to run the " << failed + missing << " runs without a result: c3reg sweep "
          << record["sweep_file"].as<std::string>("SWEEP.yaml") << (record["profile"].as<std::string>("") == "quick" ? " --quick" : "")
          << " --out " << out_dir << " --slurm\n";
  }
}

}  // namespace c3reg
