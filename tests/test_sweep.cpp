// The sweep runner: reading SWEEP.yaml (quick profile, ranges, labelled values), checking every override before
// any run, the grid it expands to, statistics, and a tiny grid end to end: restart skips finished runs, a failing
// run is reported in runs.csv and does not stop the others, a run folder planned otherwise is refused.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "c3reg/error.h"
#include "c3reg/plugin.h"
#include "c3reg/sweep/sweep_report.h"
#include "c3reg/sweep/sweep_runner.h"
#include "c3reg/sweep/sweep_spec.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

namespace fs = std::filesystem;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream s(text);
  for (std::string line; std::getline(s, line);) out.push_back(line);
  return out;
}

const c3reg::Registry& bundled_registry() { return c3reg_test::test_registry(); }
using c3reg_test::error_of;

}  // namespace

TEST_CASE("sweep spec: axes cross, ranges expand, the quick profile merges, runs are named by cell", "[sweep]") {
  c3reg_test::TempDir dir("sweep_spec");
  c3reg_test::write_file(dir / "s.yaml", R"(name: s
sequences: [a/config.yaml, b/config.yaml]
set: {registration.scales: [0.5]}
axes:
  loss: [edge_product, edge_ncc]
  keyframes.K: 1..3
  stages: [{label: two, set: {optimizer: cmaes, registration.stage_shrink: 0.5}}]
seeds: [1, 2]
quick:
  axes: {keyframes.K: [2]}
  seeds: [7]
)");
  const c3reg::SweepSpec full = c3reg::load_sweep_spec(dir / "s.yaml", false);
  REQUIRE(full.axes.size() == 3);
  CHECK(full.axes[1].values.size() == 3);
  CHECK(full.axes[1].values[2].label == "3");
  CHECK(full.axes[2].values[0].overrides.size() == 2);
  auto configs = [&](const std::vector<std::size_t>&) { return full.sequence_configs; };
  const std::vector<c3reg::SweepRun> runs = c3reg::expand_sweep(full, configs);
  CHECK(runs.size() == 2 * 3 * 1 * 2 * 2);  // losses × K × stages × sequences × seeds
  std::set<std::string> ids;
  for (const auto& r : runs) ids.insert(r.id);
  CHECK(ids.size() == runs.size());
  CHECK(runs[0].id == "loss=edge_product/keyframes.K=1/stages=two/seq1-seed1");
  CHECK(runs[0].cell_label == "edge_product, 1, two");
  // Overrides in order: set:, each axis, then the seed; the last word on a key wins.
  CHECK(runs[0].overrides.front() == "registration.scales=[0.5]");
  CHECK(runs[0].overrides.back() == "seed=1");
  CHECK(std::find(runs[0].overrides.begin(), runs[0].overrides.end(), "registration.stage_shrink=0.5") !=
        runs[0].overrides.end());

  const c3reg::SweepSpec quick = c3reg::load_sweep_spec(dir / "s.yaml", true);
  CHECK(quick.axes[1].values.size() == 1);
  CHECK(quick.axes[0].values.size() == 2);  // a merged map keeps the keys the profile does not name
  CHECK(quick.seeds == std::vector<long>{7});
}

TEST_CASE("sweep spec: bad files are refused with the line and what was expected", "[sweep]") {
  c3reg_test::TempDir dir("sweep_bad");
  auto error = [&](const std::string& text, bool quick = false) {
    c3reg_test::write_file(dir / "bad.yaml", text);
    return error_of([&] { c3reg::load_sweep_spec(dir / "bad.yaml", quick); });
  };
  const std::string head = "name: x\nsequences: [a.yaml]\n";
  CHECK_THAT(error(head + "axes:\n  loss: []\n"), Catch::Contains("bad.yaml:4") && Catch::Contains("axis 'loss' is empty"));
  CHECK_THAT(error(head + "axis:\n  loss: [edge_l1]\n"), Catch::Contains("bad.yaml:3") && Catch::Contains("did you mean 'axes'"));
  CHECK_THAT(error(head + "axes:\n  loss: [edge_l1, edge_l1]\n"), Catch::Contains("twice"));
  CHECK_THAT(error(head + "axes:\n  synth.trajectory: [simple]\n"), Catch::Contains("list of files"));
  CHECK_THAT(error("name: x\nsequences: {synth: {count: 2, trajectory: twisty}}\n"),
             Catch::Contains("bad.yaml:2") && Catch::Contains("simple, moderate or complex"));
  CHECK_THAT(error(head + "axes:\n  loss: [edge_l1]\nplots: [{type: bar, x: keyframes.K}]\n"),
             Catch::Contains("names no axis"));
  CHECK_THAT(error(head, true), Catch::Contains("no 'quick:' profile"));
  CHECK_THAT(error(head + "axes: {keyframes.K: 5..2}\n"), Catch::Contains("range 'A..B'"));
  CHECK_THAT(error_of([&] { c3reg::load_sweep_spec(dir / "missing.yaml", false); }), Catch::Contains("no such sweep file"));
}

TEST_CASE("sweep: overrides are checked against the components before any run, naming axis and value", "[sweep]") {
  c3reg_test::TempDir dir("sweep_check");
  auto check = [&](const std::string& text) {
    c3reg_test::write_file(dir / "c.yaml", "name: c\nsequences: [a.yaml]\n" + text);
    return error_of([&] { c3reg::check_sweep_overrides(c3reg::load_sweep_spec(dir / "c.yaml", false), bundled_registry()); });
  };
  CHECK(check("axes:\n  loss: [edge_product, depth_gc]\n  keyframes.K: [1, 5]\n").empty());
  CHECK_THAT(check("axes:\n  loss: [edge_product, edge_prodct]\n"),
             Catch::Contains("c.yaml:4") && Catch::Contains("value 'edge_prodct'") && Catch::Contains("did you mean 'edge_product'"));
  CHECK_THAT(check("axes:\n  keyframes.KK: [1, 2]\n"), Catch::Contains("axis 'keyframes.KK'") && Catch::Contains("did you mean 'K'"));
  CHECK_THAT(check("axes:\n  loss.tau: [1, 2]\n"), Catch::Contains("axis 'loss.tau'") && Catch::Contains("unknown key 'tau'"));
  CHECK_THAT(check("set: {optimizer: {plugin: nlopt, algorithm: LN_BOBYQ}}\n"),
             Catch::Contains("c.yaml:3: 'optimizer.algorithm'") && Catch::Contains("LN_BOBYQA"));
  // A value of set: or of an axis is blamed on its own line of the sweep file, not on a --set nobody typed.
  for (const std::string& text : {std::string("set:\n  loss: edge_product\n  threads: -1\n"),
                                  std::string("axes:\n  keyframes.K: [2,\n    -3]\n")}) {
    INFO(text);
    const std::string e = check(text);
    CHECK_THAT(e, Catch::Contains(dir / "c.yaml:5: '") && !Catch::Contains("--set"));
  }
  // Each value is fine alone; the combination is not.
  CHECK_THAT(check("axes:\n  loss: [depth_l1]\n  registration.domain: [depth, colour]\n"),
             Catch::Contains("cell 'depth_l1, colour'") && Catch::Contains("choose an edge loss"));
}

TEST_CASE("sweep statistics: mean, median, sample std and quartiles", "[sweep]") {
  const c3reg::ErrorStats s = c3reg::error_stats({4, 1, 3, 2});
  CHECK(s.n == 4);
  CHECK(s.mean == Approx(2.5));
  CHECK(s.median == Approx(2.5));
  CHECK(s.std == Approx(std::sqrt(5.0 / 3.0)));
  CHECK(s.q25 == Approx(1.75));
  CHECK(s.q75 == Approx(3.25));
  CHECK(s.min == 1);
  CHECK(s.max == 4);
  CHECK(c3reg::error_stats({}).n == 0);
}

TEST_CASE("sweep: a tiny grid runs, restarts skip finished runs, a failing run is reported and others finish", "[sweep][slow]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir dir("sweep_run");
  // A second sequence that passes every check but fails mid-run: a keyframe's target depth file is gone.
  fs::copy(seq, dir / "broken", fs::copy_options::recursive);
  for (const auto& e : fs::directory_iterator(dir / "broken/depth")) fs::remove(e.path());
  const std::string sweep = dir / "tiny.yaml";
  c3reg_test::write_file(sweep, "name: tiny\nsequences: [" + seq + "/config.yaml, broken/config.yaml]\n" + R"(set:
  registration.scales: [0.5]
  registration.write_overlays: false
  optimizer: {plugin: cmaes, population: 8, max_generations: 3}
axes:
  loss: [edge_product, edge_ncc]
seeds: [1, 2]
plots: [{type: bar, x: loss}]
)");
  const std::string out = dir / "out";
  auto r = c3reg_test::run_c3reg("sweep " + sweep + " --out " + out + " --jobs 2");
  INFO(r.output);
  CHECK(r.exit_code == 1);  // some runs failed
  CHECK_THAT(r.output, Catch::Contains("4 of 8 runs failed"));
  const std::vector<std::string> rows = lines_of(read_text(out + "/runs.csv"));
  REQUIRE(rows.size() == 9);
  CHECK(rows[0].rfind("run,loss,sequence,seed,status,rotation_error_deg,translation_error_mm", 0) == 0);
  int ok = 0, failed = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].find(",ok,") != std::string::npos) {
      ++ok;
      CHECK(rows[i].find("seq1-seed") != std::string::npos);
    }
    if (rows[i].find(",failed,") != std::string::npos) {
      ++failed;
      CHECK(rows[i].find("seq2-seed") != std::string::npos);
      CHECK(rows[i].find("depth") != std::string::npos);  // the child's error names what is missing
    }
  }
  CHECK(ok == 4);
  CHECK(failed == 4);
  CHECK(fs::exists(out + "/summary.md"));
  CHECK(fs::exists(out + "/plot1_bar_loss.png"));
  CHECK(fs::exists(out + "/sweep.yaml"));
  CHECK_THAT(read_text(out + "/summary.md"), Catch::Contains("| edge_product | 2/4 (2 failed)"));

  // Restart without the broken sequence: the four finished runs are kept as they are, nothing is run again.
  const std::string kept = read_text(out + "/runs/loss=edge_ncc/seq1-seed2/registration/result.yaml");
  c3reg_test::write_file(sweep, read_text(sweep).replace(read_text(sweep).find(", broken/config.yaml"), 20, ""));
  r = c3reg_test::run_c3reg("sweep " + sweep + " --out " + out);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("4 runs (4 finished before)"));
  CHECK(read_text(out + "/runs/loss=edge_ncc/seq1-seed2/registration/result.yaml") == kept);
  CHECK(lines_of(read_text(out + "/runs.csv")).size() == 5);

  // A run removed is run again, and only it.
  fs::remove_all(out + "/runs/loss=edge_product/seq1-seed1/registration");
  r = c3reg_test::run_c3reg("sweep " + sweep + " --out " + out);
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.output, Catch::Contains("4 runs (3 finished before)"));
  CHECK_THAT(r.output, Catch::Contains("[1/1] loss=edge_product/seq1-seed1"));

  // The same folder with other settings for a run of the same name is refused before anything runs.
  std::string text = read_text(sweep);
  text.replace(text.find("max_generations: 3"), 18, "max_generations: 4");
  c3reg_test::write_file(sweep, text);
  r = c3reg_test::run_c3reg("sweep " + sweep + " --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("planned with other settings"));
  CHECK(read_text(out + "/runs/loss=edge_ncc/seq1-seed2/registration/result.yaml") == kept);
}

TEST_CASE("paper configs: the quick profiles of Table 3, the keyframe figure and the trajectories all run", "[sweep][slow]") {
  c3reg_test::TempDir dir("sweep_paper");
  const std::string data = dir / "data";
  struct Expect {
    const char* file;
    std::size_t runs;
  };
  for (const Expect& e : {Expect{"table3_losses", 9}, Expect{"keyframes", 6}, Expect{"trajectories", 3}}) {
    INFO(e.file);
    const std::string out = dir / e.file;
    const auto r = c3reg_test::run_c3reg(std::string("sweep ") + C3REG_SOURCE_DIR + "/configs/paper/" + e.file +
                                         ".yaml --quick --data " + data + " --out " + out);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const std::vector<std::string> rows = lines_of(read_text(out + "/runs.csv"));
    CHECK(rows.size() == e.runs + 1);
    for (std::size_t i = 1; i < rows.size(); ++i) CHECK(rows[i].find(",ok,") != std::string::npos);
    const std::string summary = read_text(out + "/summary.md");
    CHECK_THAT(summary, Catch::Contains("quick profile") && Catch::Contains("Bobrow et al. 2023"));
    CHECK(fs::exists(out + "/sweep.yaml"));
  }
  // The held-out texture, and one sequence folder per trajectory type shared by the three sweeps.
  CHECK(fs::exists(data + "/moderate-30f-x0.2-heldout/seed101/gt.yaml"));
  CHECK(fs::exists(data + "/simple-30f-x0.2-heldout/seed101/gt.yaml"));
  CHECK(fs::exists(data + "/complex-30f-x0.2-heldout/seed101/gt.yaml"));
}

TEST_CASE("sweep: an output folder that is not this sweep's is refused, and left as it was", "[sweep][bad_input]") {
  c3reg_test::TempDir dir("sweep_foreign");
  c3reg_test::write_file(dir / "s.yaml", "name: s\nsequences: [" + c3reg_test::small_sequence_dir() +
                                             "/config.yaml]\nset: {registration.scales: [0.5]}\n");
  fs::create_directories(dir / "out");
  c3reg_test::write_file(dir / "out/notes.txt", "mine");
  auto r = c3reg_test::run_c3reg("sweep " + (dir / "s.yaml") + " --out " + (dir / "out") + " --dry-run");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("not a sweep's folder"));
  CHECK(read_text(dir / "out/notes.txt") == "mine");
  CHECK(!fs::exists(dir / "out/runs.csv"));
  // Another sweep's folder is refused by name.
  fs::create_directories(dir / "other");
  c3reg_test::write_file(dir / "other/sweep.yaml", "spec: {name: table3_losses}\n");
  r = c3reg_test::run_c3reg("sweep " + (dir / "s.yaml") + " --out " + (dir / "other") + " --dry-run");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Catch::Contains("holds the sweep 'table3_losses'"));
}

TEST_CASE("sweep: --plugin-path reaches every registration it starts, and --status reads a local sweep's folder", "[sweep]") {
  // The loss lives in a plugin folder named only on the sweep's command line; each run is a child `c3reg register`,
  // which must be given the folder too (it was not, and every run failed with "unknown loss").
  c3reg_test::TempDir dir("sweep_plugin_path");
  const std::string plugins = std::string(C3REG_BINARY_DIR) + "/test_plugins/good";
  c3reg_test::write_file(dir / "s.yaml", "name: s\nsequences: [" + c3reg_test::small_sequence_dir() + R"(/config.yaml]
set:
  loss: test_extra_loss
  registration.scales: [0.5]
  registration.write_overlays: false
  optimizer: {plugin: cmaes, population: 8, max_generations: 2}
)");
  const auto r = c3reg_test::run_c3reg("sweep " + (dir / "s.yaml") + " --out " + (dir / "out") + " --plugin-path " + plugins);
  INFO(r.output);
  CHECK(r.exit_code == 0);
  const std::vector<std::string> rows = lines_of(read_text(dir / "out/runs.csv"));
  REQUIRE(rows.size() == 2);
  CHECK(rows[1].find(",ok,") != std::string::npos);

  // --status on a local sweep's folder counts from the folder: a run whose result is gone has none.
  auto status = c3reg_test::run_c3reg("sweep " + (dir / "out") + " --status");
  CHECK(status.exit_code == 0);
  CHECK_THAT(status.output, Catch::Contains("1 runs: 1 done, 0 running, 0 queued, 0 failed, 0 without a result"));
  fs::remove_all(dir / "out/runs/seq1-seed1/registration");
  status = c3reg_test::run_c3reg("sweep " + (dir / "out") + " --status");
  CHECK_THAT(status.output, Catch::Contains("0 done, 0 running, 0 queued, 0 failed, 1 without a result") &&
                                Catch::Contains("no result: seq1-seed1"));
  CHECK(c3reg_test::run_c3reg("sweep " + (dir / "s.yaml") + " --status").exit_code == 1);  // a file, not a folder
}
