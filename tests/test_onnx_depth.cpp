// Depth estimator `onnx`: tiny models with closed-form outputs (tests/onnx/make_test_models.py), run through
// OpenCV DNN, turned into depth in mm at the camera's size, masked; models that do not fit are refused by name.
#include <catch2/catch.hpp>

#include <fstream>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "c3reg/atomic_file.h"
#include "c3reg/c3vd_codec.h"
#include "c3reg/error.h"
#include "c3reg/plugin.h"
#include "onnx_depth.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

using c3reg::OnnxDepth;
using c3reg::OnnxDepthSettings;
using Catch::Matchers::Contains;

namespace {

const std::string kModels = C3REG_TEST_ONNX_DIR;
// The shipped network's AbsRel on the fixture's frames (after the per-frame scale) stays below this. Measured
// 0.147, 0.148 and 0.169 on frames 0, 15 and 29 (2026-12-22, the 2-core AMD EPYC VM); the same network with random
// weights scored 0.67 on the held-out texture's frames. A broken export, input order or scale fails it.
constexpr double kShippedAbsRelBound = 0.25;

// A W x H frame of one BGR colour.
c3reg::KeyframeInput uniform_frame(int width, int height, cv::Scalar bgr) {
  c3reg::KeyframeInput k;
  k.frame_index = 3;
  k.rgb_path = "frame 3";
  k.rgb = cv::Mat(height, width, CV_8UC3, bgr);
  k.width_px = width;
  k.height_px = height;
  k.sequence_dir = kModels;
  return k;
}

OnnxDepthSettings grey_settings(int input_width, int input_height) {
  OnnxDepthSettings s;
  s.model = "grey.onnx";  // relative to the sequence folder
  s.input_width_px = input_width;
  s.input_height_px = input_height;
  return s;
}

}  // namespace

TEST_CASE("onnx depth: the network's output, scaled to mm, at the camera's size", "[onnx_depth]") {
  // BGR (30, 60, 90): the grey model gives (90 + 60 + 30) / 3 / 255 = 60 / 255 at every pixel of its input.
  const c3reg::KeyframeInput k = uniform_frame(45, 36, cv::Scalar(30, 60, 90));
  const float grey = 60.f / 255.f;
  SECTION("depth output, resized from the network's 20x16 up to 45x36") {
    const OnnxDepth net(grey_settings(20, 16));
    CHECK(net.model_path(k) == kModels + "/grey.onnx");
    const cv::Mat d = net.estimate(k);
    REQUIRE(d.type() == CV_32FC1);
    REQUIRE(d.size() == cv::Size(45, 36));
    CHECK(cv::norm(d - 100.0 * grey, cv::NORM_INF) < 1e-3);
  }
  SECTION("inverse_relative output: depth = output_scale_mm / output") {
    OnnxDepthSettings s = grey_settings(20, 16);
    s.output = "inverse_relative";
    s.output_scale_mm = 10;
    const cv::Mat d = OnnxDepth(s).estimate(k);
    CHECK(cv::norm(d - 10.0 / grey, cv::NORM_INF) < 1e-3);
  }
  SECTION("imagenet normalization: each channel minus its mean, over its std, before the network") {
    OnnxDepthSettings s = grey_settings(20, 16);
    s.normalize = "imagenet";
    const double r = 90 / 255.0, g = 60 / 255.0, b = 30 / 255.0;
    const double expected = ((r - 0.485) / 0.229 + (g - 0.456) / 0.224 + (b - 0.406) / 0.225) / 3;
    REQUIRE(expected < 0);  // the network gives a negative number here: no depth, so 0 (unknown) everywhere
    CHECK(cv::countNonZero(OnnxDepth(s).estimate(k)) == 0);
    const c3reg::KeyframeInput bright = uniform_frame(45, 36, cv::Scalar(250, 240, 230));
    const double e2 = ((230 / 255.0 - 0.485) / 0.229 + (240 / 255.0 - 0.456) / 0.224 + (250 / 255.0 - 0.406) / 0.225) / 3;
    CHECK(cv::norm(OnnxDepth(s).estimate(bright) - 100.0 * e2, cv::NORM_INF) < 1e-3);
  }
}

TEST_CASE("onnx depth: pixel for pixel when the network runs at the camera's size, and 0 outside the mask",
          "[onnx_depth]") {
  // A horizontal ramp, grey value 6x at column x; the network's input is the camera's size, so nothing is resampled.
  c3reg::KeyframeInput k = uniform_frame(40, 32, cv::Scalar(0, 0, 0));
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 40; ++x) k.rgb.at<cv::Vec3b>(y, x) = cv::Vec3b(6 * x, 6 * x, 6 * x);
  k.mask = cv::Mat(32, 40, CV_8U, cv::Scalar(255));
  k.mask(cv::Rect(0, 0, 10, 32)).setTo(0);
  const cv::Mat d = OnnxDepth(grey_settings(40, 32)).estimate(k);
  for (int x = 0; x < 40; ++x) {
    INFO("column " << x);
    CHECK(d.at<float>(17, x) == Approx(x < 10 ? 0.0 : 100.0 * 6 * x / 255.0).margin(1e-4));
  }
}

TEST_CASE("onnx depth: a missing, unreadable or ill-fitting model is refused, naming the file", "[onnx_depth][bad_input]") {
  const c3reg::KeyframeInput k = uniform_frame(45, 36, cv::Scalar(30, 60, 90));
  OnnxDepthSettings s = grey_settings(20, 16);
  s.model = "no_such_model.onnx";
  REQUIRE_THROWS_WITH(OnnxDepth(s).estimate(k), Contains(kModels + "/no_such_model.onnx: no such file"));

  const std::string junk = c3reg_test::scratch_dir("onnx_depth") + "/junk.onnx";
  std::ofstream(junk) << "this is not a protobuf";
  s.model = junk;  // absolute: the sequence folder does not apply
  REQUIRE_THROWS_WITH(OnnxDepth(s).estimate(k), Contains(junk + ": not an ONNX model"));

  s.model = "grey_fixed_16x20.onnx";
  s.input_width_px = 40;
  s.input_height_px = 32;
  REQUIRE_THROWS_WITH(OnnxDepth(s).estimate(k), Contains("grey_fixed_16x20.onnx: the model does not run on a 1x3x32x40 "
                                                         "input") && Contains("input_width_px"));
  s.input_width_px = 20;
  s.input_height_px = 16;
  CHECK(cv::norm(OnnxDepth(s).estimate(k) - 100.0 * 60 / 255, cv::NORM_INF) < 1e-3);  // at its own size it runs

  s.model = "three_channels.onnx";
  REQUIRE_THROWS_WITH(OnnxDepth(s).estimate(k), Contains("three_channels.onnx: the model's output is 1x3x16x20") &&
                                                    Contains("one channel"));

  s.model = "";  // the default: made without complaint (every component must be), refused when first used
  const OnnxDepth no_model(s);
  REQUIRE_THROWS_WITH(no_model.estimate(k), Contains("no model") && Contains("depth_estimator.model"));
}

TEST_CASE("onnx depth: the shipped network is the plugin's default, and sees the depth of a frame it never saw",
          "[onnx_depth]") {
  // The registry's onnx estimator, made from its defaults: the model beside the plugin (plugins/depth/onnx/models).
  c3reg::Registry& registry = c3reg_test::test_registry();
  const auto& info = registry.require(c3reg::ComponentKind::DepthEstimator, "onnx");
  auto net = registry.create<c3reg::DepthEstimator>("onnx", c3reg::default_params(info));
  // A phantom (seed 7) and a camera path of no training sequence (python/depth_net/recipe.py), its true depth.
  const std::string seq = c3reg_test::fixture_sequence_dir("true_depth_sequence", " --true-depth");
  const cv::Mat mask = cv::imread(seq + "/mask.png", cv::IMREAD_GRAYSCALE);
  std::vector<double> abs_rel;
  for (int f : {0, 15, 29}) {
    char name[16];
    std::snprintf(name, sizeof name, "%04d.png", f);
    c3reg::KeyframeInput k;
    k.frame_index = f;
    k.rgb_path = seq + "/rgb/" + name;
    k.rgb = cv::imread(k.rgb_path, cv::IMREAD_COLOR);
    k.width_px = k.rgb.cols;
    k.height_px = k.rgb.rows;
    k.sequence_dir = seq;
    k.mask = mask;
    const cv::Mat depth = net->estimate(k);
    REQUIRE(depth.size() == k.rgb.size());
    const cv::Mat truth = c3reg::decode_depth_u16(cv::imread(seq + "/depth_true/" + name, cv::IMREAD_UNCHANGED));
    CHECK(cv::countNonZero((depth > 0) & (mask == 0)) == 0);  // 0 outside the mask
    // AbsRel after the per-frame scale (median ratio), over pixels with a true depth.
    std::vector<double> ratio;
    for (int v = 0; v < truth.rows; ++v)
      for (int u = 0; u < truth.cols; ++u)
        if (truth.at<float>(v, u) > 0 && depth.at<float>(v, u) > 0)
          ratio.push_back(truth.at<float>(v, u) / depth.at<float>(v, u));
    REQUIRE(ratio.size() > truth.total() / 2);
    std::nth_element(ratio.begin(), ratio.begin() + ratio.size() / 2, ratio.end());
    const double s = ratio[ratio.size() / 2];
    double sum = 0;
    int n = 0;
    for (int v = 0; v < truth.rows; ++v)
      for (int u = 0; u < truth.cols; ++u) {
        const float t = truth.at<float>(v, u), d = depth.at<float>(v, u);
        if (t > 0 && d > 0) sum += std::abs(s * d - t) / t, ++n;
      }
    abs_rel.push_back(sum / n);
  }
  INFO("AbsRel per frame: " << abs_rel[0] << ", " << abs_rel[1] << ", " << abs_rel[2]);
  for (double a : abs_rel) CHECK(a < kShippedAbsRelBound);
}
