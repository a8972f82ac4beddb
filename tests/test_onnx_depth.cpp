// Depth estimator `onnx`: tiny models with closed-form outputs (tests/onnx/make_test_models.py), run through
// OpenCV DNN, turned into depth in mm at the camera's size, masked; models that do not fit are refused by name.
#include <catch2/catch.hpp>

#include <fstream>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "onnx_depth.h"
#include "test_helpers.h"

using c3reg::OnnxDepth;
using c3reg::OnnxDepthSettings;
using Catch::Matchers::Contains;

namespace {

const std::string kModels = C3REG_TEST_ONNX_DIR;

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
