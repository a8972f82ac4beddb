// Hostile but realistic inputs that once crashed c3reg or were taken silently: each must be one clear error naming
// the file (and line) and what was expected.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include <yaml-cpp/yaml.h>

#include "c3reg/config.h"
#include "c3reg/frame_pattern.h"
#include "c3reg/mesh.h"
#include "c3reg/optimizer.h"
#include "c3reg/params.h"
#include "c3reg/pose_log.h"
#include "c3reg/run_config.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

std::string run_config_error(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  return c3reg_test::error_of([&] {
    c3reg::Config config = c3reg::Config::from_string(yaml, "seq.yaml", ".");
    for (const auto& s : sets) config.apply_override(s);
    c3reg::resolve_run_config(std::move(config), c3reg_test::test_registry());
  });
}

}  // namespace

TEST_CASE("a frame pattern is data: exactly one integer field, checked when the config is read", "[bad_input]") {
  CHECK(c3reg::is_frame_index_pattern("%04d.png"));
  CHECK(c3reg::is_frame_index_pattern("frame_%d.png"));
  CHECK(c3reg::is_frame_index_pattern("100%%_%-6i.png"));
  for (const char* bad : {"%s.png", "%04d_%04d.png", "%n.png", "%ld.png", "frame.png", "%.png", "100%.png", "%"})
    CHECK_FALSE(c3reg::is_frame_index_pattern(bad));
  CHECK(c3reg::frame_name("100%%_%03d.png", 7) == "100%_007.png");
  CHECK_THAT(c3reg_test::error_of([] { c3reg::frame_name("%s.png", 1); }), Contains("exactly one integer field"));
  CHECK(c3reg::frame_index_of_name("%04d.png", "0042.png") == 42);
  CHECK(c3reg::frame_index_of_name("%04d.png", "42.png") == -1);  // not what the pattern writes for 42
  CHECK(c3reg::frame_index_of_name("%04d.png", "0042.jpg") == -1);

  // In a config: the file and line, before any data is read (snprintf once crashed on "%s.png").
  const std::string e = run_config_error("sequence:\n  mesh: m.obj\n  rgb_pattern: \"%s.png\"\n");
  CHECK_THAT(e, Contains("seq.yaml:3") && Contains("sequence.rgb_pattern") && Contains("exactly one integer field"));
  CHECK_THAT(run_config_error("sequence:\n  mesh: m.obj\n", {"sequence.rgb_pattern=%04d_%04d.png"}),
             Contains("--set sequence.rgb_pattern=%04d_%04d.png"));
  // Through the program: an error and exit 1, not a segfault.
  const auto r = c3reg_test::run_c3reg("rendergt " + c3reg_test::small_sequence_dir() +
                                       "/config.yaml --quiet --out /tmp/c3reg_never --set 'sequence.rgb_pattern=%s.png'");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("exactly one integer field"));
}

TEST_CASE("a gap in the frame files is an error naming the missing file", "[bad_input]") {
  c3reg_test::TempDir dir("gap");
  const std::string seq = dir / "seq";
  fs::copy(c3reg_test::small_sequence_dir(), seq, fs::copy_options::recursive);
  fs::remove(seq + "/rgb/0005.png");
  const auto r = c3reg_test::run_c3reg("rendergt " + seq + "/config.yaml --quiet --out " + (dir / "gt") +
                                       " --set sequence.num_frames=0");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(seq + "/rgb/0005.png: no such file, but 24 later frames up to " + seq +
                                "/rgb/0029.png exist") &&
                           Contains("set sequence.num_frames: 5"));
  CHECK_FALSE(fs::exists(dir / "gt"));
}

TEST_CASE("a mesh with NaN, infinite, overflowing or only degenerate vertices is refused", "[bad_input]") {
  c3reg_test::TempDir dir("bad_mesh");
  auto error_for = [&](const std::string& vertex) {
    c3reg_test::write_file(dir / "m.obj", "v 0 0 0\nv 1 0 0\n" + vertex + "\nf 1 2 3\n");
    return c3reg_test::error_of([&] { c3reg::load_obj(dir / "m.obj"); });
  };
  for (const char* v : {"v 0 nan 0", "v 0 1 inf", "v 0 1e400 0", "v -1e39 1 0"}) {
    INFO(v);
    CHECK_THAT(error_for(v), Contains(dir / "m.obj:3") && Contains("not a finite number"));
  }
  CHECK(error_for("v 0 1 0").empty());
  // Every triangle of zero area: nothing to render, so every pose would score the same.
  CHECK_THAT(error_for("v 2 0 0"), Contains("m.obj") && Contains("zero area"));
  fs::create_directories(dir / "folder.obj");
  CHECK_THAT(c3reg_test::error_of([&] { c3reg::load_obj(dir / "folder.obj"); }),
             Contains("folder.obj: is a folder, not a mesh"));
  CHECK_THAT(c3reg_test::error_of([&] { c3reg::PoseLog(dir.path(), c3reg::PoseMatrixOrder::ColumnMajor); }),
             Contains(dir.path() + ": is a folder, not a pose log file"));
}

TEST_CASE("a YAML key given twice is an error naming both lines", "[bad_input]") {
  auto error_of_yaml = [](const std::string& yaml) {
    return c3reg_test::error_of([&] { c3reg::Config::from_string(yaml, "run.yaml"); });
  };
  CHECK_THAT(error_of_yaml("seed: 1\nloss: edge_ncc\nseed: 2\n"),
             Contains("run.yaml:3") && Contains("'seed' is given twice (lines 1 and 3)"));
  CHECK_THAT(error_of_yaml("optimizer:\n  - plugin: cmaes\n    population: 10\n    population: 20\n"),
             Contains("run.yaml:4") && Contains("'population' is given twice"));
  CHECK(error_of_yaml("a:\n  seed: 1\nb:\n  seed: 2\n").empty());  // the same key in two sections is fine
}

TEST_CASE("set overrides: a broken YAML value is a YAML error, and a bad value names the --set", "[bad_input]") {
  c3reg::Config config = c3reg::Config::from_string("loss: edge_ncc\n", "run.yaml");
  CHECK_THAT(c3reg_test::error_of([&] { config.apply_override("optimizer=[{plugin: cmaes"); }),
             Contains("--set optimizer=[{plugin: cmaes") && Contains("YAML syntax error"));
  const std::string e = run_config_error("sequence:\n  mesh: m.obj\n", {"threads=-1"});
  CHECK_THAT(e, Contains("--set threads=-1"));
  CHECK_THAT(e, !Contains("seq.yaml:1"));
}

TEST_CASE("a parameter is read only as the type it was declared with", "[bad_input]") {
  std::string canonical, why;
  REQUIRE(c3reg::parse_param_value(c3reg::ParamSpec::Double("x", 0.1, 0, 1, "", "a number"), "0.1", &canonical, &why));
  c3reg::Params p;
  p.set("x", canonical);
  CHECK(p.get_double("x") == 0.1);
  CHECK_THAT(c3reg_test::error_of([&] { p.get_int("x"); }), Contains("'x' = '0.1'") && Contains("whole number"));
  CHECK_THAT(c3reg_test::error_of([&] { p.get_bool("x"); }), Contains("a bool"));
}

TEST_CASE("a flat objective is an error that says why, whatever the optimizer's batch size", "[bad_input]") {
  auto constant = [](const std::vector<Eigen::VectorXd>& xs) { return std::vector<double>(xs.size(), 1.0); };
  auto bowl = [](const std::vector<Eigen::VectorXd>& xs) {
    std::vector<double> v;
    for (const auto& x : xs) v.push_back(x.squaredNorm());
    return v;
  };
  auto points = [](int n, int first) {
    std::vector<Eigen::VectorXd> xs;
    for (int i = 0; i < n; ++i) xs.push_back(Eigen::VectorXd::Constant(6, 0.01 * (first + i)));
    return xs;
  };
  // A population at once.
  c3reg::BatchObjective flat = c3reg::refuse_flat_objective(constant, "stage 1");
  CHECK_THAT(c3reg_test::error_of([&] { flat(points(20, 0)); }),
             Contains("stage 1: the objective is flat") && Contains("scores 1") && Contains("scope mask"));
  // One point at a time (a local method), repeated points not counted.
  c3reg::BatchObjective one_by_one = c3reg::refuse_flat_objective(constant, "stage 2");
  for (int i = 0; i < 11; ++i) CHECK_NOTHROW(one_by_one(points(1, i)));
  CHECK_NOTHROW(one_by_one(points(1, 3)));
  CHECK_THROWS_WITH(one_by_one(points(1, 11)), Contains("stage 2: the objective is flat"));
  // An objective that varies is left alone, before and after the check.
  c3reg::BatchObjective fine = c3reg::refuse_flat_objective(bowl, "stage 3");
  CHECK(fine(points(20, 0))[2] == Approx(6 * 0.02 * 0.02));
  CHECK_NOTHROW(fine(std::vector<Eigen::VectorXd>(20, Eigen::VectorXd::Zero(6))));
}

TEST_CASE("an all-zero scope mask, or a blur wider than a stage's image, is refused rather than 'registered'",
          "[bad_input]") {
  c3reg_test::TempDir dir("flat");
  const std::string seq = dir / "seq";
  fs::copy(c3reg_test::small_sequence_dir(), seq, fs::copy_options::recursive);
  const cv::Mat mask = cv::imread(seq + "/mask.png", cv::IMREAD_UNCHANGED);
  REQUIRE(!mask.empty());
  cv::imwrite(seq + "/mask.png", cv::Mat::zeros(mask.size(), mask.type()));
  auto r = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + (dir / "out") +
                                 " --set 'registration.scales=[0.125]' --set 'optimizer=cmaes'");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("the objective is flat"));
  CHECK_FALSE(fs::exists(dir / "out"));
  r = c3reg_test::run_c3reg("register " + c3reg_test::small_sequence_dir() + "/config.yaml --quiet --out " +
                            (dir / "out") + " --set edges.sigma_px=20");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("--set edges.sigma_px=20") && Contains("[0, 10]"));
}

TEST_CASE("a path that is not UTF-8 is written as valid UTF-8 YAML, its bytes kept as \\xNN", "[bad_input]") {
  YAML::Node node;
  node["config_file"] = std::string("/data/se\xE9q/config.yaml");  // Latin-1 é: not UTF-8
  node["mesh"] = std::string("/data/caf\xC3\xA9.obj");             // UTF-8 é: kept as it is
  node["list"].push_back(std::string("\xFF\xFE"));
  const std::string text = c3reg::yaml_text(node);
  const YAML::Node back = YAML::Load(text);
  CHECK(back["config_file"].as<std::string>() == "/data/se\\xE9q/config.yaml");
  CHECK(back["mesh"].as<std::string>() == "/data/caf\xC3\xA9.obj");
  CHECK(back["list"][0].as<std::string>() == "\\xFF\\xFE");
  int foreign_bytes = 0;  // every byte beyond ASCII is the one valid é
  for (unsigned char c : text) foreign_bytes += c >= 0x80 && c != 0xC3 && c != 0xA9;
  CHECK(foreign_bytes == 0);
}

TEST_CASE("an empty config, and a mesh that is not a tube, are named as such", "[bad_input]") {
  c3reg_test::TempDir dir("weak");
  c3reg_test::write_file(dir / "empty.yaml", "# nothing yet\n");
  auto r = c3reg_test::run_c3reg("register " + (dir / "empty.yaml") + " --quiet --out " + (dir / "out"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir / "empty.yaml:1") && Contains("holds no settings"));
  CHECK_THAT(r.output, !Contains("pose"));
  // A flat square: a mesh, but no lumen to fly through.
  c3reg_test::write_file(dir / "flat.obj", "v 0 0 0\nv 100 0 0\nv 100 100 0\nv 0 100 0\nf 1 2 3\nf 1 3 4\n");
  r = c3reg_test::run_c3reg("synth sequence --mesh " + (dir / "flat.obj") + " --frames 2 --out " + (dir / "seq"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir / "flat.obj: ") && Contains("does not look like a tube"));
  CHECK_FALSE(fs::exists(dir / "seq"));
}

TEST_CASE("quality.frame_loss: auto is gradient correlation for depth, the registration's loss for colour, and a bad "
          "name or a depth loss in the colour domain is an error naming the line",
          "[bad_input][quality]") {
  const auto resolved = [](const std::string& yaml) {
    return c3reg::resolve_run_config(c3reg::Config::from_string(yaml, "seq.yaml", "."), c3reg_test::test_registry())
        .quality.frame_loss;
  };
  CHECK(resolved("sequence: {mesh: m.obj}\nloss: {plugin: edge_product}\n") == "depth_gc");
  CHECK(resolved("sequence: {mesh: m.obj}\nloss: {plugin: edge_ncc}\nregistration: {domain: colour}\n") == "edge_ncc");
  // That fallback's per-frame test is unmeasured: the frames are scored, but the verdict does not judge by them.
  CHECK_FALSE(c3reg::resolve_run_config(c3reg::Config::from_string("sequence: {mesh: m.obj}\nloss: {plugin: edge_ncc}\n"
                                                                   "registration: {domain: colour}\n", "seq.yaml", "."),
                                        c3reg_test::test_registry())
                  .quality.frame_loss_in_verdict);
  CHECK(c3reg::resolve_run_config(c3reg::Config::from_string("sequence: {mesh: m.obj}\n", "seq.yaml", "."),
                                  c3reg_test::test_registry())
            .quality.frame_loss_in_verdict);
  CHECK(resolved("sequence: {mesh: m.obj}\nloss: {plugin: edge_product}\nquality: {frame_loss: edge_dice}\n") ==
        "edge_dice");
  const std::string unknown = run_config_error("sequence: {mesh: m.obj}\nquality:\n  frame_loss: depth_gcc\n");
  CHECK_THAT(unknown, Contains("seq.yaml:3") && Contains("quality.frame_loss") && Contains("unknown loss 'depth_gcc'"));
  const std::string colour = run_config_error(
      "sequence: {mesh: m.obj}\nloss: {plugin: edge_product}\nregistration: {domain: colour}\nquality:\n"
      "  frame_loss: depth_gc\n");
  CHECK_THAT(colour, Contains("seq.yaml:5") && Contains("compares depth"));
}
