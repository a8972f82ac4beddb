// `c3reg depth` and `synth sequence --true-depth`: the estimator's depth written for a frame range in C3VD's
// encoding, read back unchanged; the true depth equal to rendergt's at the ground truth; bad ranges refused whole.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "c3reg/c3vd_codec.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

std::string true_depth_sequence() { return c3reg_test::fixture_sequence_dir("true_depth_sequence", " --true-depth"); }

cv::Mat read_u16(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  INFO(path);
  REQUIRE(m.type() == CV_16UC1);
  return m;
}

}  // namespace

TEST_CASE("synth sequence --true-depth: depth_true/ is rendergt's depth at the ground truth", "[depth_frames]") {
  const std::string seq = true_depth_sequence();
  const std::string out = c3reg_test::scratch_dir("truedepth") + "/gt";
  const auto r = c3reg_test::run_c3reg("rendergt " + seq + "/config.yaml --transform " + seq + "/gt.yaml --out " + out +
                                       " --set sequence.num_frames=3 --quiet");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  for (int f = 0; f < 3; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%04d", f);
    const cv::Mat truth = read_u16(seq + "/depth_true/" + name + ".png");
    const cv::Mat rendered = read_u16(out + "/" + name + "_depth.tiff");
    REQUIRE(truth.size() == rendered.size());
    // Both are the same raycast of the same surface, one from the synthetic camera path and one from the pose log
    // through the hand-eye calibration: they agree to the encoding's step nearly everywhere.
    cv::Mat diff;
    cv::absdiff(truth, rendered, diff);
    CHECK(cv::countNonZero(diff > 2) < 0.002 * diff.total());
    CHECK(cv::countNonZero(truth) > 0.5 * truth.total());
  }
}

TEST_CASE("c3reg depth: the estimator's frames of a range, C3VD-encoded, with a record that reads them back",
          "[depth_frames]") {
  const std::string seq = true_depth_sequence();
  const std::string out = c3reg_test::scratch_dir("depthcmd") + "/depth";
  const auto r = c3reg_test::run_c3reg("depth " + seq + "/config.yaml --first 3 --last 5 --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  // The files estimator's depth is the sequence's depth/ frames, masked: written again, it comes back unchanged.
  const cv::Mat mask = cv::imread(seq + "/mask.png", cv::IMREAD_GRAYSCALE);
  for (int f = 3; f <= 5; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%04d", f);
    cv::Mat given = read_u16(seq + "/depth/" + name + ".png");
    given.setTo(0, mask == 0);
    CHECK(cv::norm(given, read_u16(out + "/" + name + "_depth.tiff"), cv::NORM_INF) <= 1);
  }
  CHECK_FALSE(fs::exists(out + "/0002_depth.tiff"));
  CHECK_FALSE(fs::exists(out + "/0006_depth.tiff"));
  const YAML::Node record = YAML::LoadFile(out + "/depth.yaml");
  CHECK(record["estimator"].as<std::string>() == "files");
  CHECK(record["frames"].as<int>() == 3);
  CHECK(record["read_back_with"]["pattern"].as<std::string>() == "%04d_depth.tiff");
  CHECK(record["config"]["depth_estimator"]["plugin"].as<std::string>() == "files");
  CHECK(record["machine"]);

  // Registering from the written folder, as the record says: the files estimator reads what was written.
  const auto again = c3reg_test::run_c3reg("depth " + seq + "/config.yaml --first 4 --last 4 --out " + out + "2" +
                                           " --set depth_estimator.folder=" + out +
                                           " --set depth_estimator.pattern=%04d_depth.tiff");
  INFO(again.output);
  REQUIRE(again.exit_code == 0);
  CHECK(cv::norm(read_u16(out + "/0004_depth.tiff"), read_u16(out + "2/0004_depth.tiff"), cv::NORM_INF) == 0);
}

TEST_CASE("c3reg depth: an onnx network chosen on the command line, its output in mm", "[depth_frames]") {
  // The grey test model outputs the frame's mean of R, G, B / 255 per pixel; x 100 mm.
  const std::string seq = true_depth_sequence();
  const std::string out = c3reg_test::scratch_dir("depthonnx") + "/depth";
  const auto r = c3reg_test::run_c3reg("depth " + seq + "/config.yaml --last 0 --out " + out +
                                       " --set depth_estimator.plugin=onnx --set depth_estimator.model=" +
                                       std::string(C3REG_TEST_ONNX_DIR) + "/grey.onnx"
                                       " --set depth_estimator.input_width_px=338 --set depth_estimator.input_height_px=270");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const cv::Mat rgb = cv::imread(seq + "/rgb/0000.png", cv::IMREAD_COLOR);
  const cv::Mat depth = c3reg::decode_depth_u16(read_u16(out + "/0000_depth.tiff"));
  const cv::Mat mask = cv::imread(seq + "/mask.png", cv::IMREAD_GRAYSCALE);
  // Compare where the frame is smooth, away from the resize's interpolation across edges: the mask's centre.
  const int u = rgb.cols / 2 + 10, v = rgb.rows / 2 + 10;
  REQUIRE(mask.at<uint8_t>(v, u) > 0);
  const cv::Vec3b p = rgb.at<cv::Vec3b>(v, u);
  const double expected_mm = 100.0 * (p[0] + p[1] + p[2]) / 3.0 / 255.0;
  CHECK(std::abs(depth.at<float>(v, u) - expected_mm) < 3.0);
  CHECK(depth.at<float>(0, 0) == 0);  // outside the scope mask
}

TEST_CASE("c3reg depth: a range outside the video, or an existing folder, is refused with nothing written",
          "[depth_frames]") {
  const std::string seq = true_depth_sequence();
  const std::string dir = c3reg_test::scratch_dir("depthbad");
  auto r = c3reg_test::run_c3reg("depth " + seq + "/config.yaml --first 10 --last 99 --out " + dir + "/d");
  CHECK(r.exit_code != 0);
  CHECK_THAT(r.output, Contains("frames 10 to 99 asked") && Contains("frames 0 to 29"));
  CHECK_FALSE(fs::exists(dir + "/d"));
  fs::create_directories(dir + "/kept");
  { std::ofstream(dir + "/kept/note.txt") << "mine"; }
  r = c3reg_test::run_c3reg("depth " + seq + "/config.yaml --last 1 --out " + dir + "/kept");
  CHECK(r.exit_code != 0);
  CHECK(fs::exists(dir + "/kept/note.txt"));
  CHECK_FALSE(fs::exists(dir + "/kept/0000_depth.tiff"));
  r = c3reg_test::run_c3reg("depth " + seq + "/config.yaml --last 1 --out " + seq + "/depth");
  CHECK(r.exit_code != 0);  // over the estimator's own input folder
  CHECK(fs::exists(seq + "/depth/0001.png"));
}
