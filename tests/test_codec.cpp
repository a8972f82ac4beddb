// C3VD's 16-bit encodings (depth 0-100 mm, normals ±1, flow ±20 px) and the checked depth-frame reader.
#include <catch2/catch.hpp>

#include "test_helpers.h"

#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "c3reg/atomic_file.h"
#include "c3reg/c3vd_codec.h"
#include "c3reg/error.h"

using Catch::Matchers::Contains;

namespace {

const double kDepthStepMm = 100.0 / 65535.0;

std::string temp_dir() { return c3reg_test::scratch_dir("codec"); }

cv::Mat ramp_depth_mm(int w, int h) {
  cv::Mat depth(h, w, CV_32F);
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) depth.at<float>(r, c) = static_cast<float>(100.0 * (r * w + c) / (w * h - 1));
  return depth;
}

}  // namespace

TEST_CASE("codec: depth round-trips within one quantization step, out-of-range values clamp", "[codec]") {
  const cv::Mat depth = ramp_depth_mm(37, 23);
  const cv::Mat code = c3reg::encode_depth_u16(depth);
  REQUIRE(code.type() == CV_16UC1);
  CHECK(code.at<uint16_t>(0, 0) == 0);
  CHECK(code.at<uint16_t>(22, 36) == 65535);
  const cv::Mat back = c3reg::decode_depth_u16(code);
  REQUIRE(back.type() == CV_32FC1);
  CHECK(cv::norm(back, depth, cv::NORM_INF) <= kDepthStepMm);

  cv::Mat odd(1, 4, CV_32F);
  odd.at<float>(0) = -5;
  odd.at<float>(1) = 150;
  odd.at<float>(2) = std::nanf("");
  odd.at<float>(3) = 50;
  const cv::Mat odd_code = c3reg::encode_depth_u16(odd);
  CHECK(odd_code.at<uint16_t>(0) == 0);
  CHECK(odd_code.at<uint16_t>(1) == 65535);
  CHECK(odd_code.at<uint16_t>(2) == 0);
  CHECK(odd_code.at<uint16_t>(3) == 32768);  // 50 mm = 32767.5, rounded half away from zero
}

TEST_CASE("codec: a depth frame written as 16-bit PNG and TIFF reads back in mm", "[codec]") {
  const cv::Mat depth = ramp_depth_mm(40, 30);
  const std::string dir = temp_dir();
  for (const char* name : {"/0000.png", "/0000.tiff"}) {
    const std::string path = dir + name;
    REQUIRE(cv::imwrite(path, c3reg::encode_depth_u16(depth)));
    const cv::Mat read = c3reg::read_depth_frame(path, 40, 30);
    REQUIRE(read.type() == CV_32FC1);
    CHECK(cv::norm(read, depth, cv::NORM_INF) <= kDepthStepMm);
  }
}

TEST_CASE("codec: wrong size, bit depth, channels and missing depth frames are refused naming the file",
          "[codec]") {
  const std::string dir = temp_dir();
  const std::string small = dir + "/small.png";
  REQUIRE(cv::imwrite(small, cv::Mat(48, 64, CV_16UC1, cv::Scalar(1000))));
  REQUIRE_THROWS_WITH(c3reg::read_depth_frame(small, 80, 60), Contains(small) && Contains("is 64x48, expected 80x60"));

  const std::string eight_bit = dir + "/eight.png";
  REQUIRE(cv::imwrite(eight_bit, cv::Mat(60, 80, CV_8UC1, cv::Scalar(10))));
  REQUIRE_THROWS_WITH(c3reg::read_depth_frame(eight_bit, 80, 60),
                      Contains(eight_bit) && Contains("is 8-bit, expected 16-bit (C3VD depth: 0-65535 = 0-100 mm)"));

  const std::string colour = dir + "/colour.png";
  REQUIRE(cv::imwrite(colour, cv::Mat(60, 80, CV_16UC3, cv::Scalar(1, 2, 3))));
  REQUIRE_THROWS_WITH(c3reg::read_depth_frame(colour, 80, 60), Contains(colour) && Contains("has 3 channels"));

  const std::string missing = dir + "/missing.png";
  REQUIRE_THROWS_WITH(c3reg::read_depth_frame(missing, 80, 60), Contains(missing));
}

TEST_CASE("codec: normals put x in the file's R channel and round-trip", "[codec]") {
  cv::Mat normals(1, 3, CV_32FC3);
  normals.at<cv::Vec3f>(0) = cv::Vec3f(1, 0, -1);
  normals.at<cv::Vec3f>(1) = cv::Vec3f(0.6f, -0.8f, 0);
  normals.at<cv::Vec3f>(2) = cv::Vec3f(0, 0, 1);
  const cv::Mat code = c3reg::encode_normals_u16(normals);
  REQUIRE(code.type() == CV_16UC3);
  // OpenCV images are BGR and cv::imwrite writes channel 2 as the file's R.
  CHECK(code.at<cv::Vec3w>(0) == cv::Vec3w(0, 32768, 65535));

  const std::string path = temp_dir() + "/normals.png";
  REQUIRE(cv::imwrite(path, code));
  const cv::Mat read = cv::imread(path, cv::IMREAD_UNCHANGED);
  REQUIRE(read.type() == CV_16UC3);
  const cv::Mat back = c3reg::decode_normals_u16(read);
  CHECK(cv::norm(back, normals, cv::NORM_INF) <= 1.0 / 65535);
}

TEST_CASE("codec: flow puts dx in R and dy in G (±20 px) and round-trips", "[codec]") {
  cv::Mat flow(1, 3, CV_32FC2);
  flow.at<cv::Vec2f>(0) = cv::Vec2f(20, -20);
  flow.at<cv::Vec2f>(1) = cv::Vec2f(0, 0);
  flow.at<cv::Vec2f>(2) = cv::Vec2f(-3.25f, 7.5f);
  const cv::Mat code = c3reg::encode_flow_u16(flow);
  REQUIRE(code.type() == CV_16UC3);
  CHECK(code.at<cv::Vec3w>(0) == cv::Vec3w(0, 0, 65535));
  CHECK(code.at<cv::Vec3w>(1) == cv::Vec3w(0, 32768, 32768));
  const cv::Mat back = c3reg::decode_flow_u16(code);
  CHECK(cv::norm(back, flow, cv::NORM_INF) <= 40.0 / 65535);
}

TEST_CASE("codec: flow without a value is B = 65535 with zero motion, and decodes to NaN", "[codec]") {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat flow(1, 3, CV_32FC2);
  flow.at<cv::Vec2f>(0) = cv::Vec2f(nan, nan);
  flow.at<cv::Vec2f>(1) = cv::Vec2f(1.5f, nan);  // half a value is no value
  flow.at<cv::Vec2f>(2) = cv::Vec2f(-25.f, 25.f);  // beyond ±20 px: clamped, still a value
  const cv::Mat code = c3reg::encode_flow_u16(flow);
  CHECK(code.at<cv::Vec3w>(0) == cv::Vec3w(65535, 32768, 32768));
  CHECK(code.at<cv::Vec3w>(1) == cv::Vec3w(65535, 32768, 32768));
  CHECK(code.at<cv::Vec3w>(2) == cv::Vec3w(0, 65535, 0));
  const cv::Mat back = c3reg::decode_flow_u16(code);
  CHECK(std::isnan(back.at<cv::Vec2f>(0)[0]));
  CHECK(std::isnan(back.at<cv::Vec2f>(1)[1]));
  CHECK(back.at<cv::Vec2f>(2)[0] == -20.f);
  CHECK(back.at<cv::Vec2f>(2)[1] == 20.f);
}
