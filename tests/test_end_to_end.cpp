// The whole path through the c3reg program on a small synthetic sequence: registration must come close to the hidden
// ground truth, and write a complete, reproducible result.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>

#include <algorithm>

#include <opencv2/imgcodecs.hpp>

#include <fstream>
#include <set>
#include <sstream>

#include "c3reg/config.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"
#include "test_fixture_sequence.h"

using Catch::Matchers::Contains;

using c3reg_test::output_field;

namespace {

// Errors of a registration against the hidden ground truth, as `c3reg evaluate` prints them (a field it stops
// printing fails the test), checked against the same errors computed here from the two files.
struct Errors {
  double r0_deg, t0_mm, r1_deg, t1_mm;
};

Errors evaluated(const std::string& result_yaml, const std::string& gt_yaml) {
  const auto eval = c3reg_test::run_c3reg("evaluate " + result_yaml + " --gt " + gt_yaml + " --initial");
  INFO(eval.output);
  REQUIRE(eval.exit_code == 0);
  const Errors e{output_field(eval.output, "initial_rotation_error_deg"), output_field(eval.output, "initial_translation_error_mm"),
                 output_field(eval.output, "\nrotation_error_deg"), output_field(eval.output, "\ntranslation_error_mm")};
  const Eigen::Isometry3d T_gt = c3reg::read_transform_file(gt_yaml, "ground_truth_transform");
  const c3reg::TransformError final_error = c3reg::transform_error(T_gt, c3reg::read_transform_file(result_yaml, "final_transform"));
  const c3reg::TransformError initial_error =
      c3reg::transform_error(T_gt, c3reg::read_transform_file(result_yaml, "initial_transform"));
  CHECK(e.r1_deg == Approx(final_error.rotation_deg).margin(1e-4));  // evaluate prints 4 decimals
  CHECK(e.t1_mm == Approx(final_error.translation_mm).margin(1e-4));
  CHECK(e.r0_deg == Approx(initial_error.rotation_deg).margin(1e-4));
  CHECK(e.t0_mm == Approx(initial_error.translation_mm).margin(1e-4));
  return e;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

}  // namespace

TEST_CASE("a small registration recovers the hidden ground truth and writes a complete result", "[end-to-end]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  REQUIRE(std::filesystem::exists(seq + "/config.yaml"));
  c3reg_test::TempDir out("e2e");
  auto reg = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + out / "result" +
                                   " --set keyframes.K=3 --set registration.scales=[0.25,0.5,1]"
                                   // Three stages, as synth wrote them before it chose scales by resolution (this
                                   // 338-px fixture now gets two), with a small, capped first one: seconds, not minutes.
                                   " --set 'optimizer=[{plugin: cmaes, population: 24, sigma0: 0.1, tol_sigma: 0.01,"
                                   " max_generations: 40}, {plugin: cmaes, population: 24, sigma0: 0.3, tol_sigma: 0.005},"
                                   " {plugin: cmaes, population: 12, sigma0: 0.3, tol_sigma: 0.005}]'");
  INFO(reg.output);
  REQUIRE(reg.exit_code == 0);
  const Errors e = evaluated(out / "result/result.yaml", seq + "/gt.yaml");
  CHECK(e.r0_deg > 1.0);
  CHECK(e.t0_mm > 1.0);
  // Measured (the 2-core VM, this build): 1.20° and 1.28 mm from 5.43° / 5.69 mm off. Bounded at twice that, so a
  // change to the optimizer or the renderer may move it, but not by much; 2.5°, which halving the start's error
  // allowed, fails.
  CHECK(e.r1_deg < 2.4);
  CHECK(e.t1_mm < 2.6);

  YAML::Node result = YAML::LoadFile(out / "result/result.yaml");
  CHECK(result["final_transform"]["matrix_row_major"].size() == 16);
  CHECK(result["seed"].as<int>() == 7);
  CHECK(result["config"]["optimizer"][0]["population"].as<int>() == 24);
  CHECK(result["config"]["keyframes"]["K"].as<int>() == 3);
  CHECK_FALSE(result["machine"].as<std::string>().empty());
  CHECK(result["loss_final"].as<double>() < result["loss_initial"].as<double>());
  REQUIRE(result["stages"].size() == 3);
  REQUIRE(result["keyframes"].size() == 3);
  // generations.csv: its header, then one row of 12 numbers per report, of every stage in turn.
  const std::vector<std::string> csv = lines_of(out / "result/generations.csv");
  REQUIRE(csv.size() > 3);
  CHECK(csv[0].rfind("stage,generation,evaluations,best_loss", 0) == 0);
  std::set<int> stages;
  for (std::size_t i = 1; i < csv.size(); ++i) {
    std::stringstream row(csv[i]);
    std::vector<double> values;
    for (std::string field; std::getline(row, field, ',');) values.push_back(std::stod(field));
    INFO(csv[i]);
    REQUIRE(values.size() == 12);
    stages.insert(static_cast<int>(values[0]));
  }
  CHECK(stages == std::set<int>{1, 2, 3});
  // An overlay of each keyframe at the initial and at the final transform, at the frames' size.
  const cv::Mat frame = cv::imread(seq + "/rgb/0000.png");
  REQUIRE_FALSE(frame.empty());
  for (const auto& k : result["keyframes"])
    for (const char* which : {"initial", "final"}) {
      char name[64];
      std::snprintf(name, sizeof name, "overlays/keyframe_%04d_%s.png", k.as<int>(), which);
      const cv::Mat overlay = cv::imread(out / ("result/" + std::string(name)));
      INFO(name);
      REQUIRE_FALSE(overlay.empty());
      CHECK(overlay.size() == frame.size());
    }
}

TEST_CASE("the colour domain registers a matte sequence from its frames' edges, closer than it started",
          "[end-to-end][colour]") {
  // The paper's baseline: edges of the grey frames against a Lambertian render lit from the camera, on the matte
  // fixture (no highlights, which that render lacks), from 5.4 degrees and 7.7 mm off. Its answer depends on the
  // search's seed far more than a depth-domain one does: the run below, seeds 1 to 12 (the 2-core VM, 2026-12-24),
  // ended 0.61-3.47 deg (median 1.47) and 1.15-2.73 mm (median 1.77) off. So the bounds sit above the worst of the
  // twelve, which a different CPU's last bits are unlikely to cross; a run that stays at the start, or leaves it for a
  // worse pose, fails. At 12 x 25 candidates per stage (this test's budget before) the same seeds ended 1.88-5.59 deg
  // off, seed 1 further than it started, which is why it buys the larger budget: the same 12 s, since the stages end
  // on sigma_tolerance or soon after.
  const std::string seq = c3reg_test::matte_sequence_dir();
  REQUIRE(std::filesystem::exists(seq + "/config.yaml"));
  {
    // The same scene and noise as the small sequence, less the highlights: never brighter, much darker where they were.
    const cv::Mat matte = cv::imread(seq + "/rgb/0005.png");
    const cv::Mat glossy = cv::imread(c3reg_test::small_sequence_dir() + "/rgb/0005.png");
    REQUIRE(matte.size() == glossy.size());
    cv::Mat brighter, darker;
    cv::compare(matte, glossy + cv::Scalar::all(1), brighter, cv::CMP_GT);
    cv::compare(matte + cv::Scalar::all(40), glossy, darker, cv::CMP_LT);
    CHECK(cv::countNonZero(brighter.reshape(1)) == 0);
    CHECK(cv::countNonZero(darker.reshape(1)) > 100);
  }
  c3reg_test::TempDir out("colour");
  // Two stages of 16 x 80 at 1/4 and 1/2 of the fixture's 338x270, one recentring, no quality report: 12 s on the
  // 2-core VM.
  auto reg = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + out / "result" +
                                   " --set registration.domain=colour --set loss=edge_product"
                                   " --set keyframes.K=3 --set optimizer=cmaes"
                                   " --set optimizer.population=16 --set optimizer.max_generations=80"
                                   " --set 'registration.scales=[0.25,0.5]' --set registration.face_recentres=1"
                                   " --set quality.uncertainty=false --set quality.frame_scores=false"
                                   " --set registration.write_overlays=false");
  INFO(reg.output);
  REQUIRE(reg.exit_code == 0);
  CHECK_THAT(reg.output, Contains("colour domain"));
  const YAML::Node result = YAML::LoadFile(out / "result/result.yaml");
  REQUIRE(result["domain"]);
  CHECK(result["domain"].as<std::string>() == "colour");
  CHECK(result["config"]["registration"]["domain"].as<std::string>() == "colour");
  REQUIRE(result["stages"].size() == 2);
  // Both losses are the finest stage's.
  CHECK(result["loss_final"].as<double>() <= result["loss_initial"].as<double>());
  const Errors e = evaluated(out / "result/result.yaml", seq + "/gt.yaml");
  CHECK(e.r0_deg > 5);
  CHECK(e.t0_mm > 7);
  CHECK(e.r1_deg < 4.0);
  CHECK(e.t1_mm < 3.5);
}

TEST_CASE("registration.candidates: the later stage runs from each distinct start and keeps the lowest loss",
          "[end-to-end]") {
  // Two cheap stages (a few seconds): the second starts from the first's three best distinct points.
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("candidates");
  const auto r = c3reg_test::run_c3reg(
      "register " + seq + "/config.yaml --quiet --out " + out / "result" +
      " --set keyframes.K=2 --set 'registration.scales=[0.125,0.25]' --set registration.candidates=3"
      " --set registration.face_recentres=0 --set optimizer=cmaes --set optimizer.population=8"
      " --set optimizer.max_generations=6 --set quality.uncertainty=false --set quality.frame_scores=false"
      " --set registration.write_overlays=false");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("stage 2 start 3/3"));
  const YAML::Node result = YAML::LoadFile(out / "result/result.yaml");
  REQUIRE(result["stages"].size() == 2);
  CHECK(result["stages"][0]["start_losses"].size() == 1);
  const auto losses = result["stages"][1]["start_losses"].as<std::vector<double>>();
  REQUIRE(losses.size() == 3);
  // The stage's loss is the best start's, and its evaluations are every start's.
  CHECK(result["stages"][1]["best_loss"].as<double>() <= *std::min_element(losses.begin(), losses.end()) + 1e-12);
  CHECK(result["stages"][1]["evaluations"].as<long>() >= 3 * 8);
  CHECK(result["stages"][1]["pivot_model_mm"].size() == 3);
}

TEST_CASE("the same config and seed register to the same transform, to every digit", "[end-to-end]") {
  // One cheap stage (3 s each on the loaded VM), twice: a registration must not depend on thread timing or leftover
  // state.
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("deterministic");
  const std::string args = "register " + seq + "/config.yaml --quiet --set keyframes.K=2 --set registration.scales=[0.125]"
                           " --set optimizer=cmaes --set optimizer.population=8 --set optimizer.max_generations=6 --out ";
  std::vector<std::string> transforms;
  for (const char* name : {"a", "b"}) {
    const auto r = c3reg_test::run_c3reg(args + out / name);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const YAML::Node result = YAML::LoadFile(out / (std::string(name) + "/result.yaml"));
    transforms.push_back(c3reg::yaml_text(result["final_transform"]));
    CHECK(result["evaluations"].as<long>() > 8);
  }
  INFO(transforms[0]);
  CHECK(transforms[0] == transforms[1]);
  // And it moved: the transform is the optimizer's, not the start returned unchanged.
  const YAML::Node result = YAML::LoadFile(out / "a/result.yaml");
  CHECK(c3reg::yaml_text(result["final_transform"]) != c3reg::yaml_text(result["initial_transform"]));
}

TEST_CASE("a result folder that exists is not replaced without --overwrite", "[end-to-end]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("exists");
  std::filesystem::create_directories(out / "result");
  c3reg_test::write_file(out / "result/keep.txt", "earlier work");
  auto reg = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + out / "result");
  CHECK(reg.exit_code != 0);
  CHECK_THAT(reg.output, Contains("already exists"));
  CHECK(std::filesystem::exists(out / "result/keep.txt"));
}
