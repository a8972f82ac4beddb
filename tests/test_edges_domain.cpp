// registration.domain edges (C3VDv3's registration from predicted edge images): an edge map's features, the edge
// images' checks, and a registration from the images synth writes.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "c3reg/c3vd_codec.h"
#include "c3reg/edges.h"
#include "c3reg/error.h"
#include "c3reg/feature_domain.h"
#include "c3reg/run_config.h"
#include "c3reg/sequence_inputs.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"
#include "test_fixture_sequence.h"

using Catch::Matchers::Contains;

namespace {

// The fixture's recipe with edges/ beside depth/: the same frames and depth as the small sequence.
std::string edges_sequence() { return c3reg_test::fixture_sequence_dir("edges_sequence", " --edge-images"); }

// A sequence whose only setting that matters here is its folder (read_edge_map reads nothing else of it).
c3reg::SequenceSettings sequence_in(const std::string& dir) {
  c3reg::SequenceSettings s;
  s.dir = dir;
  return s;
}

}  // namespace

TEST_CASE("an edge map keeps a one-pixel contour at a quarter of its size, and blurs it as Canny's edges are",
          "[edges][edges-domain]") {
  // A vertical line one pixel wide at x = 41 of a 160 x 120 map: INTER_AREA to 40 x 30 leaves 0.25 in column 10.
  cv::Mat full(120, 160, CV_32F, cv::Scalar(0));
  full.col(41).setTo(1);
  cv::Mat quarter;
  cv::resize(full, quarter, cv::Size(40, 30), 0, 0, cv::INTER_AREA);
  REQUIRE(quarter.at<float>(15, 10) == Approx(0.25f));
  const cv::Mat valid(30, 40, CV_8U, cv::Scalar(1));
  c3reg::EdgeSettings settings;
  c3reg::KeyframeFeatures f;
  c3reg::compute_target_features(c3reg::FeatureDomain::Edges, quarter, valid, settings,
                                 c3reg::kNeedEdges | c3reg::kNeedBlurredEdges, &f);
  CHECK(cv::countNonZero(f.edges) == 30);
  CHECK(cv::countNonZero(f.edges.col(10)) == 30);
  // An isolated straight edge peaks at 1 after the normalized blur, and falls off as the Gaussian of sigma_px.
  CHECK(f.blurred_edges.at<float>(15, 10) == Approx(1.0f).margin(1e-5));
  const double sigma = settings.sigma_px;
  CHECK(f.blurred_edges.at<float>(15, 13) == Approx(std::exp(-9.0 / (2 * sigma * sigma))).margin(1e-3));
  // Outside the valid pixels nothing is an edge.
  cv::Mat half_valid = valid.clone();
  half_valid.colRange(0, 20).setTo(0);
  c3reg::compute_edge_map_features(quarter, half_valid, settings, c3reg::kNeedEdges, &f);
  CHECK(cv::countNonZero(f.edges) == 0);
  // The render side of the edges domain is the depth domain's: a depth step gives Canny edges there.
  cv::Mat depth(30, 40, CV_32F, cv::Scalar(20));
  depth.colRange(20, 40).setTo(40);
  c3reg::compute_render_features(c3reg::FeatureDomain::Edges, depth, valid, settings, c3reg::kNeedEdges, &f);
  CHECK(cv::countNonZero(f.edges) >= 30);
  CHECK(f.depth_mm.data == depth.data);
  CHECK_THROWS_WITH(c3reg::compute_edge_map_features(cv::Mat(30, 40, CV_8U), valid, settings, c3reg::kNeedEdges, &f),
                    Contains("edge_map must be CV_32F"));
}

TEST_CASE("read_edge_map binarizes at the threshold of the type's full scale and refuses a wrong image by name",
          "[edges-domain]") {
  c3reg_test::TempDir dir("edge_map");
  std::filesystem::create_directories(dir / "edges");
  c3reg::SequenceSettings s = sequence_in(dir.path());
  s.edges_threshold = 0.5;
  // 8-bit grey: 127 is below half of 255, 128 reaches it.
  cv::Mat grey(4, 6, CV_8U, cv::Scalar(0));
  grey.at<uchar>(1, 1) = 127;
  grey.at<uchar>(2, 3) = 128;
  REQUIRE(cv::imwrite(dir / "edges/0003.png", grey));
  cv::Mat map = c3reg::read_edge_map(s, 3, 6, 4);
  REQUIRE(map.type() == CV_32F);
  CHECK(map.at<float>(1, 1) == 0);
  CHECK(map.at<float>(2, 3) == 1);
  CHECK(cv::countNonZero(map) == 1);
  // 16-bit colour: the grey of (0, 40000, 0) is 0.587 · 40000 = 23480, below 0.5 · 65535; white is above.
  cv::Mat colour(4, 6, CV_16UC3, cv::Scalar(0, 0, 0));
  colour.at<cv::Vec3w>(0, 0) = cv::Vec3w(0, 40000, 0);
  colour.at<cv::Vec3w>(3, 5) = cv::Vec3w(65535, 65535, 65535);
  REQUIRE(cv::imwrite(dir / "edges/0004.png", colour));
  map = c3reg::read_edge_map(s, 4, 6, 4);
  CHECK(map.at<float>(0, 0) == 0);
  CHECK(map.at<float>(3, 5) == 1);
  CHECK(cv::countNonZero(map) == 1);
  // A lower threshold takes the green pixel too.
  s.edges_threshold = 0.3;
  CHECK(cv::countNonZero(c3reg::read_edge_map(s, 4, 6, 4)) == 2);
  // Wrong size, missing file: one error naming the file and what was expected.
  CHECK_THROWS_WITH(c3reg::read_edge_map(s, 3, 8, 4),
                    Contains("edges/0003.png: edge image is 6x4, expected 8x4") && Contains("the camera's size"));
  CHECK_THROWS_WITH(c3reg::read_edge_map(s, 5, 6, 4),
                    Contains("edges/0005.png: no such file") && Contains("sequence.edges_folder"));
  cv::Mat floats(4, 6, CV_32F, cv::Scalar(0));
  REQUIRE(cv::imwrite(dir / "edges/0006.tiff", floats));
  s.edges_pattern = "%04d.tiff";
  CHECK_THROWS_WITH(c3reg::read_edge_map(s, 6, 6, 4), Contains("edges/0006.tiff: edge image must be 8- or 16-bit"));
}

TEST_CASE("synth --edge-images writes the depth domain's edges of depth/ as 0/255 images of the frames' size",
          "[edges-domain][synth]") {
  const std::string seq = edges_sequence();
  const cv::Mat edges = cv::imread(seq + "/edges/0005.png", cv::IMREAD_UNCHANGED);
  const cv::Mat rgb = cv::imread(seq + "/rgb/0005.png");
  REQUIRE_FALSE(edges.empty());
  CHECK(edges.type() == CV_8UC1);
  CHECK(edges.size() == rgb.size());
  CHECK(cv::countNonZero(edges != 0 & edges != 255) == 0);
  // The same pixels the depth domain finds in that frame's depth at full size.
  const cv::Mat depth = c3reg::decode_depth_u16(cv::imread(seq + "/depth/0005.png", cv::IMREAD_UNCHANGED));
  const cv::Mat mask = cv::imread(seq + "/mask.png", cv::IMREAD_GRAYSCALE);
  c3reg::KeyframeFeatures f;
  c3reg::compute_edge_features(depth, c3reg::make_valid_mask(mask, c3reg::EdgeSettings().border_erosion_px),
                               c3reg::EdgeSettings(), c3reg::kNeedEdges, &f);
  CHECK(cv::countNonZero(f.edges) > 100);
  CHECK(cv::countNonZero((edges != 0) != (f.edges != 0)) == 0);
}

TEST_CASE("registration.domain edges registers from the edge images alone, and refuses a loss that reads depth",
          "[end-to-end][edges-domain]") {
  const std::string seq = edges_sequence();
  c3reg_test::TempDir out("edges_domain");
  // The colour test's budget: two stages of 16 x 80 at 1/4 and 1/2 of the 338x270 frames, K = 3. The depth
  // estimator points at a folder that does not exist, so reading any depth would fail the run: the edge images are
  // all it registers from.
  const std::string settings =
      " --set registration.domain=edges --set loss=edge_product --set keyframes.K=3 --set optimizer=cmaes"
      " --set depth_estimator.folder=no_depth_here"
      " --set optimizer.population=16 --set optimizer.max_generations=80 --set 'registration.scales=[0.25,0.5]'"
      " --set registration.face_recentres=1 --set quality.uncertainty=false --set registration.write_overlays=false";
  const auto reg = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + out / "result" + settings);
  INFO(reg.output);
  REQUIRE(reg.exit_code == 0);
  CHECK_THAT(reg.output, Contains("edges domain"));
  const YAML::Node result = YAML::LoadFile(out / "result/result.yaml");
  CHECK(result["domain"].as<std::string>() == "edges");
  // The frames are scored with the registration's own edge loss: depth_gc would need target depth.
  REQUIRE(result["frame_scores"]);
  CHECK(result["frame_scores"]["loss"].as<std::string>() == "edge_product");
  const Eigen::Isometry3d T_gt = c3reg::read_transform_file(seq + "/gt.yaml", "ground_truth_transform");
  const auto start = c3reg::transform_error(T_gt, c3reg::read_transform_file(out / "result/result.yaml", "initial_transform"));
  const auto end = c3reg::transform_error(T_gt, c3reg::read_transform_file(out / "result/result.yaml", "final_transform"));
  CHECK(start.rotation_deg > 5);
  CHECK(start.translation_mm > 5);
  // Seeds 1-8 of this run (the 2-core VM, 2026-12-24) ended 0.24-0.55 deg and 0.23-0.55 mm off; the depth domain
  // from the same fixture's depth/ at the same budget 0.21-2.49 deg and 0.11-1.88 mm (two of its eight above
  // 1 deg). The bounds sit about twice above the edges domain's worst: a run that moved only halfway fails.
  CHECK(end.rotation_deg < 1.0);
  CHECK(end.translation_mm < 1.0);

  // A loss that compares depth has nothing to read: refused when the config is read, naming the key and the loss.
  c3reg_test::TempDir out2("edges_domain_depth_loss");
  const auto refused = c3reg_test::run_c3reg("register " + seq + "/config.yaml --quiet --out " + out2 / "result" +
                                             " --set registration.domain=edges --set loss=depth_l1");
  CHECK(refused.exit_code != 0);
  CHECK_THAT(refused.output, Contains("registration.domain") && Contains("'depth_l1' compares depth") &&
                                 Contains("'edges' does not have"));
  CHECK_FALSE(std::filesystem::exists(out2 / "result"));
}
