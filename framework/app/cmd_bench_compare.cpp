// `c3reg bench compare OLD.json NEW.json`: each benchmark figure side by side with its ratio; exits 1 when accuracy
// was lost beyond the tolerance or something slowed down beyond the ratio, so a change can be gated on it.
#include <cstdio>
#include <iostream>

#include "c3reg/bench_compare.h"
#include "c3reg/error.h"
#include "commands.h"

namespace c3reg_app {

namespace {

void describe(const char* label, const c3reg::BenchResults& r) {
  std::printf("%s %s: %s, %s, profile %s\n", label, r.path.c_str(), r.c3reg_version.c_str(), r.date_utc.c_str(),
              r.profile.c_str());
  std::printf("    machine: %s\n", r.machine.c_str());
}

std::string value_text(bool present, double v) { return present ? c3reg::number_text(v, 4) : "-"; }

}  // namespace

void add_bench_compare_command(CLI::App& bench, Action* action) {
  auto* cmd = bench.add_subcommand(
      "compare", "Compare two benchmark result files (benchmarks/suite.sh): exit 0 = no regression, 1 = a regression, 2 = bad input");
  struct Args {
    std::string old_path, new_path;
    c3reg::CompareSettings settings;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("old", a->old_path, "Baseline results (JSON)")->required();
  cmd->add_option("new", a->new_path, "New results (JSON)")->required();
  cmd->add_option("--accuracy-tolerance", a->settings.accuracy_tolerance,
                  "Flag an accuracy figure that grows by more than this (its unit: deg, mm) ...")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--accuracy-ratio", a->settings.accuracy_ratio, "... and by more than this factor")
      ->capture_default_str()->check(CLI::Range(1.0, 1e9));
  cmd->add_option("--max-slowdown", a->settings.max_slowdown, "Flag a speed figure slower by more than this factor")
      ->capture_default_str()->check(CLI::Range(1.0, 1e9));
  cmd->callback([action, a]() {
    *action = [a]() {
      c3reg::BenchResults old_results, new_results;
      std::vector<c3reg::CompareRow> rows;
      try {
        old_results = c3reg::read_bench_results(a->old_path);
        new_results = c3reg::read_bench_results(a->new_path);
        rows = c3reg::compare_bench(old_results, new_results, a->settings);
      } catch (const c3reg::Error& e) {
        // Exit 2, not 1: a gate must tell "the change regressed" from "the comparison could not be made".
        std::cerr << "c3reg: error: " << e.what() << "\n";
        return 2;
      }
      describe("old", old_results);
      describe("new", new_results);
      if (old_results.machine != new_results.machine)
        std::printf("note: the machines differ, so speed ratios compare machines as much as code\n");
      std::printf("\n%-44s %-9s %10s %10s %7s\n", "figure", "unit", "old", "new", "ratio");
      int flagged = 0;
      for (const auto& r : rows) {
        const std::string ratio = r.in_old && r.in_new ? value_text(true, r.ratio) : "-";
        std::printf("%-44s %-9s %10s %10s %7s%s%s\n", r.name.c_str(), r.unit.c_str(),
                    value_text(r.in_old, r.old_value).c_str(), value_text(r.in_new, r.new_value).c_str(), ratio.c_str(),
                    r.flagged ? "  REGRESSION: " : "", r.flagged ? r.why.c_str() : "");
        flagged += r.flagged;
      }
      std::printf("\n%zu figures, %d flagged (accuracy: worse by > %g and > %gx; speed: slower by > %gx)\n",
                  rows.size(), flagged, a->settings.accuracy_tolerance, a->settings.accuracy_ratio,
                  a->settings.max_slowdown);
      return flagged == 0 ? 0 : 1;
    };
  });
}

}  // namespace c3reg_app
