// The loss landscape: on a scene whose targets were rendered at a known transform, every slice's minimum lies at
// the truth's unit-box coordinate (1-D and 2-D); its CSV and landscape.yaml read back as written; bad arguments
// are refused before any output appears.
#include <catch2/catch.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

#include "c3reg/analysis/heat_map.h"
#include "c3reg/analysis/landscape.h"
#include "c3reg/error.h"
#include "edge_scene.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

namespace la = c3reg::analysis;
using c3reg_test::Scene;

namespace {

// The truth as seen from a centre displaced from it by x_unit in the truth's own box.
Eigen::Isometry3d displaced_centre(const Scene& scene, const Eigen::VectorXd& x_unit) {
  return scene.objective(scene.T_world_model).model_transform(x_unit);
}

}  // namespace

TEST_CASE("landscape: each parameter's slice has its minimum at the truth", "[landscape]") {
  Scene scene;
  const double offsets[6] = {0.35, -0.3, 0.4, -0.35, 0.3, -0.4};
  for (int p = 0; p < 6; ++p) {
    INFO("parameter " << la::parameter_names()[p]);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
    x[p] = offsets[p];
    const c3reg::EdgeObjective objective = scene.objective(displaced_centre(scene, x));
    const la::MarkedPoint truth = la::mark_point(objective, "truth", scene.T_world_model);
    // A one-parameter displacement about the pivot leaves the truth on that parameter's slice, at -offset.
    CHECK(truth.unit[p] == Approx(-offsets[p]).margin(1e-9));
    CHECK(truth.unit.norm() == Approx(offsets[p] < 0 ? -offsets[p] : offsets[p]).margin(1e-9));
    const la::Slice1D s = la::slice_1d(objective, p, 41);
    REQUIRE(s.argmin() >= 0);
    // Within two samples (0.1): a sample of gamma (0.005 rad, roll about the wall's normal) moves the box's corners
    // by 0.25 px, below what the edges resolve. A sign or pivot error would put the minimum 0.6 or more away.
    CHECK(std::abs(s.unit[s.argmin()] - truth.unit[p]) <= 0.1 + 1e-9);
    CHECK_FALSE(s.min_at_face());
    CHECK(s.physical[40] == Approx(scene.half_range[p]));
    CHECK(truth.slice_loss[p] == Approx(truth.loss).epsilon(1e-12));  // on the slice, so the same point
  }
}

TEST_CASE("landscape: the 2-D slice has its minimum at the truth", "[landscape]") {
  Scene scene;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  x[0] = 0.3;   // alpha
  x[3] = -0.4;  // tx
  const c3reg::EdgeObjective objective = scene.objective(displaced_centre(scene, x));
  const la::MarkedPoint truth = la::mark_point(objective, "truth", scene.T_world_model);
  const la::Slice2D s = la::slice_2d(objective, 0, 3, 21);
  const auto [ia, ib] = s.argmin();
  REQUIRE(ia >= 0);
  INFO("truth at " << truth.unit.transpose() << ", minimum at " << s.unit_a[ia] << ", " << s.unit_b[ib]);
  CHECK(std::abs(s.unit_a[ia] - truth.unit[0]) <= 0.1 + 1e-9);
  CHECK(std::abs(s.unit_b[ib] - truth.unit[3]) <= 0.1 + 1e-9);
  // Far corners are worse than the minimum: the slice is not flat.
  CHECK(s.loss[0] > s.loss[ib * 21 + ia]);
}

TEST_CASE("landscape: the slices' CSV reads back as written, a malformed one is refused with its line", "[landscape]") {
  Scene scene;
  const c3reg::EdgeObjective objective = scene.objective(scene.T_world_model);
  la::StageLandscapeOptions options;
  options.points = 5;
  const la::StageLandscape L = la::stage_landscape(objective, 0, 1.0, options, {{"truth", scene.T_world_model}});
  CHECK(L.evaluations == 1 + 6 * 5 + 7);
  CHECK(L.renders == L.evaluations * 3);
  c3reg_test::TempDir dir("landscape-csv");
  const std::string path = dir.path() + "/slices.csv";
  c3reg_test::write_file(path, la::slices_csv(L));
  const std::vector<la::Slice1D> back = la::read_slices_csv(path);
  REQUIRE(back.size() == 6);
  for (int p = 0; p < 6; ++p) {
    CHECK(back[p].parameter == p);
    CHECK(back[p].unit == L.slices[p].unit);
    CHECK(back[p].physical == L.slices[p].physical);
    CHECK(back[p].loss == L.slices[p].loss);
  }
  c3reg_test::write_file(path, "parameter,unit,physical,loss\nalpha,0,0,0.5\nroll,0,0,0.5\n");
  CHECK_THAT(c3reg_test::error_of([&] { la::read_slices_csv(path); }),
             Catch::Contains("slices.csv:3") && Catch::Contains("unknown parameter 'roll'"));
  c3reg_test::write_file(path, "parameter,unit,physical,loss\nalpha,0,x,0.5\n");
  CHECK_THAT(c3reg_test::error_of([&] { la::read_slices_csv(path); }),
             Catch::Contains("slices.csv:2") && Catch::Contains("expected a number"));
}

TEST_CASE("landscape: heat map refuses a grid of the wrong size", "[landscape]") {
  la::HeatMap map;
  map.x = {0, 1, 2};
  map.y = {0, 1};
  map.values = {1, 2, 3, 4, 5};
  CHECK_THAT(c3reg_test::error_of([&] { la::draw_heat_map(map); }), Catch::Contains("5 values for a 3 x 2 grid"));
  map.values.push_back(6);
  map.marks.push_back({"truth", 5.0, 0.5, cv::Scalar(0, 0, 255)});  // off the grid: drawn at the border
  const cv::Mat img = la::draw_heat_map(map);
  CHECK(img.cols == 640);
  CHECK(img.type() == CV_8UC3);
}

TEST_CASE("c3reg landscape: files whose minima match landscape.yaml, bad arguments refused, nothing left behind",
          "[landscape][cli]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir dir("landscape-cli");
  const std::string out = dir.path() + "/land";
  const std::string base = "landscape " + seq + "/config.yaml --transform " + seq + "/gt.yaml --gt " + seq + "/gt.yaml";
  auto r = c3reg_test::run_c3reg(base + " --out " + out + " --stages 1 --points 7 --pair alpha,tx --pair-points 3");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const YAML::Node y = YAML::LoadFile(out + "/landscape.yaml");
  REQUIRE(y["stages"].size() == 1);
  const YAML::Node stage = y["stages"][0];
  CHECK(stage["stage"].as<int>() == 1);
  CHECK(stage["points"].as<int>() == 7);
  CHECK(y["config"]["seed"]);
  CHECK(y["machine"]);
  // Through the truth itself, the truth is the box's centre.
  for (double u : stage["marks"]["truth"]["unit"].as<std::vector<double>>()) CHECK(std::abs(u) < 1e-9);
  CHECK(y["truth_in_first_stage_box_about_start"]["inside_box"]);
  const std::vector<la::Slice1D> slices = la::read_slices_csv(out + "/" + stage["csv"].as<std::string>());
  REQUIRE(slices.size() == 6);
  for (const auto& s : slices) {
    const YAML::Node p = stage["parameters"][la::parameter_names()[s.parameter]];
    CHECK(p["min_unit"].as<double>() == s.unit[s.argmin()]);
    CHECK(p["min_loss"].as<double>() == s.loss[s.argmin()]);
    CHECK(p["min_at_face"].as<bool>() == s.min_at_face());
  }
  CHECK(std::filesystem::exists(out + "/stage1_slices.png"));
  CHECK(std::filesystem::exists(out + "/stage1_pair.png"));
  CHECK(stage["pair"]["min_unit"].size() == 2);

  // Refused before any output: an existing folder, a stage the config does not have, a bad pair or point count.
  const std::string fresh = dir.path() + "/never";
  for (const auto& [args, message] : std::vector<std::pair<std::string, std::string>>{
           {base + " --out " + out, "exists"},
           {base + " --out " + fresh + " --stages 3", "--stages 3: expected a stage number from 1 to 2"},
           {base + " --out " + fresh + " --pair alpha,roll", "unknown parameter 'roll'"},
           {base + " --out " + fresh + " --pair alpha", "expected two parameter names"},
           {base + " --out " + fresh + " --points 41,21,11", "one per chosen stage (2), got 3"},
           {"landscape " + seq + "/config.yaml --transform " + seq + "/config.yaml --out " + fresh,
            "has no 'final_transform' or 'ground_truth_transform'"}}) {
    const auto bad = c3reg_test::run_c3reg(args);
    INFO(args << "\n" << bad.output);
    CHECK(bad.exit_code == 1);
    CHECK_THAT(bad.output, Catch::Contains(message));
    CHECK_FALSE(std::filesystem::exists(fresh));
  }
}
