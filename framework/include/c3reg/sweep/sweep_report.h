// What a sweep writes about its runs: runs.csv (one row a run), summary.md (per cell: mean, median and spread of
// the errors, beside a reference such as the paper's) and PNG plots of the errors.
#pragma once

#include <string>
#include <vector>

#include "c3reg/sweep/sweep_spec.h"

namespace c3reg {

struct RunRecord {
  const SweepRun* run = nullptr;
  enum class Status { Pending, Succeeded, Failed } status = Status::Pending;
  bool has_errors = false;  // the sequence has a ground truth (gt.yaml)
  double rotation_error_deg = 0, translation_error_mm = 0;
  double initial_rotation_error_deg = 0, initial_translation_error_mm = 0;
  double loss_final = 0, wall_time_s = 0;
  long evaluations = 0;
  std::string message;  // why it failed
};
const char* run_status_name(RunRecord::Status status);

// Reads result.yaml of a finished run (and gt.yaml beside the sequence's config, if any) into *record.
void read_run_result(const std::string& result_yaml, RunRecord* record);

std::string runs_csv(const SweepSpec& spec, const std::vector<RunRecord>& records);

struct ErrorStats {
  int n = 0;
  double mean = 0, median = 0, std = 0, min = 0, max = 0, q25 = 0, q75 = 0;
};
ErrorStats error_stats(std::vector<double> values);

struct SweepRecordInfo {
  std::string date_utc, machine, version, commit;
  double wall_time_s = 0;   // this invocation
  double run_time_s = 0;    // sum of every finished run's wall time (also those of earlier invocations)
  int jobs = 0, threads_per_run = 0;
  int max_sequences = 0;  // > 0: a partial run of the sweep (its first N sequences)
  int slurm_submission = 0;  // > 0: merged after that Slurm submission (wall time counts from its sbatch)
};
std::string summary_markdown(const SweepSpec& spec, const std::vector<RunRecord>& records, const SweepRecordInfo& info,
                             const std::vector<std::string>& plot_files);

// Writes each of spec.plots as PNG into dir (rotation and translation panels side by side); returns file names.
std::vector<std::string> write_sweep_plots(const SweepSpec& spec, const std::vector<RunRecord>& records,
                                           const std::string& dir);

}  // namespace c3reg
