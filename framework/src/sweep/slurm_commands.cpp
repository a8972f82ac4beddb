// Running sbatch and squeue, and the paths of a Slurm submission.
#include "slurm_commands.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "c3reg/error.h"
#include "c3reg/atomic_file.h"
#include "c3reg/config.h"

extern char** environ;

namespace c3reg::slurm {

CommandResult run_command(const std::vector<std::string>& argv) {
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) fail(std::string("cannot make a pipe to run ") + argv.at(0) + ": " + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 1);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[1]);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fd[1]);
  CommandResult result;
  if (rc != 0) {
    close(pipe_fd[0]);
    result.status = 127;
    result.output = argv[0] + ": " + std::strerror(rc);
    return result;
  }
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(pipe_fd[0], buffer, sizeof buffer);
    if (n > 0) result.output.append(buffer, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  close(pipe_fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::vector<QueuedTask> queued_tasks() {
  // %F the array's job id, %K the task's index (N/A for a plain job), %T the state; -r: a line per array task.
  const CommandResult r = run_command({"squeue", "--me", "--noheader", "--array", "--format=%F|%K|%T"});
  if (r.status != 0) {
    std::string message = r.output;
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r')) message.pop_back();
    fail("squeue: cannot read the queue (exit " + std::to_string(r.status) + "): " + message);
  }
  std::vector<QueuedTask> tasks;
  std::size_t start = 0;
  while (start < r.output.size()) {
    std::size_t end = r.output.find('\n', start);
    if (end == std::string::npos) end = r.output.size();
    const std::string line = r.output.substr(start, end - start);
    start = end + 1;
    const std::size_t a = line.find('|'), b = line.find('|', a == std::string::npos ? a : a + 1);
    if (a == std::string::npos || b == std::string::npos) continue;
    QueuedTask t;
    t.job_id = line.substr(0, a);
    const std::string index = line.substr(a + 1, b - a - 1);
    char* stop = nullptr;
    const long i = std::strtol(index.c_str(), &stop, 10);
    t.array_index = !index.empty() && stop && *stop == '\0' ? static_cast<int>(i) : -1;
    t.state = line.substr(b + 1);
    tasks.push_back(t);
  }
  return tasks;
}

std::string slurm_dir(const std::string& out_dir) { return join_path(out_dir, "slurm"); }
std::string submissions_file(const std::string& out_dir) { return join_path(slurm_dir(out_dir), "submissions.yaml"); }
std::string submission_dir(const std::string& out_dir, int n) {
  return join_path(slurm_dir(out_dir), "submit-" + std::to_string(n));
}
std::string logs_dir(const std::string& out_dir) { return join_path(slurm_dir(out_dir), "logs"); }
std::string all_runs_file(const std::string& out_dir) { return join_path(slurm_dir(out_dir), "runs.txt"); }
std::string task_record_file(const std::string& run_dir) { return join_path(run_dir, "task.yaml"); }

YAML::Node newest_submission(const std::string& out_dir) {
  const std::string path = submissions_file(out_dir);
  const YAML::Node none(YAML::NodeType::Map);
  if (!path_exists(path)) return none;
  const YAML::Node all = load_yaml_file(path, "Slurm submission record");
  return all.IsSequence() && all.size() > 0 ? all[all.size() - 1] : none;
}

std::string task_failure_text(const std::string& record_path) {
  const YAML::Node f = load_yaml_file(record_path, "task record");
  return f["reason"].as<std::string>("?") + " (task " + f["task"].as<std::string>("?") + " on " +
         f["node"].as<std::string>("?") + "; logs: " + f["register_log"].as<std::string>("?") + ", " +
         f["slurm_log"].as<std::string>("?") + ")";
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path + ": cannot read the task list (is the sweep folder on a filesystem this node shares?)");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

}  // namespace c3reg::slurm
