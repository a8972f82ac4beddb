// Regression gating on benchmark results: the JSON files benchmarks/suite.sh writes, read back and compared figure by
// figure, so a maintainer (or CI) can refuse a change that loses accuracy or speed.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace c3reg {

struct BenchFigure {
  std::string name, unit;
  std::string better;  // "lower" or "higher"
  std::string kind;    // "accuracy", "speed", or "info" (shown, never flagged)
  double value = 0;
};

struct BenchResults {
  std::string path, profile, machine, c3reg_version, date_utc;
  std::map<std::string, BenchFigure> figures;  // by name
};

// Error "FILE:LINE: ..." for malformed JSON, "FILE: ..." for a missing file or a figure without name/value/kind.
BenchResults read_bench_results(const std::string& path);

struct CompareSettings {
  // An accuracy figure is flagged when it grows by more than accuracy_tolerance (absolute, in its unit) and by more
  // than accuracy_ratio (relative): small errors may wobble by a few hundredths without meaning anything.
  double accuracy_tolerance = 0.05;
  double accuracy_ratio = 1.25;
  // A speed figure is flagged when it is slower by more than this factor (time up, or rate down).
  double max_slowdown = 1.2;
};

struct CompareRow {
  std::string name, unit, kind;
  double old_value = 0, new_value = 0;
  double ratio = 0;  // new / old
  bool in_old = true, in_new = true;
  bool flagged = false;
  std::string why;  // when flagged
};

// Every figure of either file, in name order. A figure of OLD missing from NEW is flagged (a benchmark stopped
// running); one only in NEW is listed, not flagged. Error when the profiles differ (quick against full).
std::vector<CompareRow> compare_bench(const BenchResults& old_results, const BenchResults& new_results,
                                      const CompareSettings& settings);

}  // namespace c3reg
