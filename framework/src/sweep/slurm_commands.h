// The Slurm commands a sweep calls (sbatch, squeue), run as child processes with their output captured, and the
// layout of a submission in the sweep's folder. Private to framework/src/sweep.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace c3reg::slurm {

struct CommandResult {
  int status = 0;      // exit status; 127 when the program was not found, 128 + N when signal N ended it
  std::string output;  // stdout and stderr together
};
// Runs argv[0] (looked up on PATH) with its output captured; Error only when no process can be started at all.
CommandResult run_command(const std::vector<std::string>& argv);

// TEXT as one word for bash: '...' with each ' written as '\''.
std::string shell_quote(const std::string& text);

// An array task (or a job) in the queue: squeue --me, one line per array task.
struct QueuedTask {
  std::string job_id;     // the array's job id (or the job's)
  int array_index = -1;   // -1 for a job that is not an array
  std::string state;      // PENDING, RUNNING, COMPLETING, ...
};
// Error naming squeue's message when the queue cannot be read (no cluster, munge down).
std::vector<QueuedTask> queued_tasks();

// Where a submission's files are, under OUT/slurm.
std::string slurm_dir(const std::string& out_dir);
std::string submissions_file(const std::string& out_dir);       // slurm/submissions.yaml
std::string submission_dir(const std::string& out_dir, int n);  // slurm/submit-N
std::string logs_dir(const std::string& out_dir);               // slurm/logs (Slurm's own output of each task)
std::string all_runs_file(const std::string& out_dir);          // slurm/runs.txt: every run id of the sweep, in order
std::string task_record_file(const std::string& run_dir);       // runs/<id>/task.yaml: why a task failed

// The newest entry of slurm/submissions.yaml; an empty map, whose keys all read as absent, when OUT was never
// submitted.
YAML::Node newest_submission(const std::string& out_dir);
// A failed task's record (task_record_file) as one line: "REASON (task JOB_INDEX on NODE; logs: ..., ...)".
std::string task_failure_text(const std::string& record_path);

// The lines of a task list (runs.txt, sequences.txt); Error naming the file when it is missing.
std::vector<std::string> read_lines(const std::string& path);

}  // namespace c3reg::slurm
