// C3VD's 16-bit encodings of depth, normals and flow, and the checked reader of depth frames.
#include "c3reg/c3vd_codec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "c3reg/error.h"
#include "c3reg/image_io.h"

namespace c3reg {
namespace {

constexpr double kCodeMax = 65535.0;

// Linear map of [lo, hi] onto 0..65535, clamped and rounded; non-finite values (unknown) become `fallback`.
uint16_t to_code(double v, double lo, double hi, uint16_t fallback) {
  if (!std::isfinite(v)) return fallback;
  const double code = (std::clamp(v, lo, hi) - lo) / (hi - lo) * kCodeMax;
  return static_cast<uint16_t>(code + 0.5);  // code >= 0: rounds half up, as lround, without its call
}

float from_code(uint16_t code, double lo, double hi) {
  return static_cast<float>(lo + code / kCodeMax * (hi - lo));
}

void require_type(const cv::Mat& m, int type, const char* what, const char* expected) {
  if (m.type() != type)
    fail(std::string(what) + ": expected a " + expected + " image, got type " + std::to_string(m.type()) +
         " with " + std::to_string(m.channels()) + " channel(s)");
}

const char* bit_depth_name(int depth) {
  switch (depth) {
    case CV_8U: return "8-bit";
    case CV_8S: return "8-bit signed";
    case CV_16U: return "16-bit";
    case CV_16S: return "16-bit signed";
    case CV_32S: return "32-bit integer";
    case CV_32F: return "32-bit float";
    case CV_64F: return "64-bit float";
    default: return "of an unknown bit depth";
  }
}

}  // namespace

cv::Mat encode_depth_u16(const cv::Mat& depth_mm, double full_scale_mm) {
  if (depth_mm.channels() != 1 || (depth_mm.depth() != CV_32F && depth_mm.depth() != CV_64F))
    fail("encode_depth_u16: expected a single-channel float depth image (mm), got type " +
         std::to_string(depth_mm.type()));
  cv::Mat depth;
  depth_mm.convertTo(depth, CV_64F);
  cv::Mat code(depth.size(), CV_16UC1);
  for (int r = 0; r < depth.rows; ++r)
    for (int c = 0; c < depth.cols; ++c) code.at<uint16_t>(r, c) = to_code(depth.at<double>(r, c), 0, full_scale_mm, 0);
  return code;
}

cv::Mat decode_depth_u16(const cv::Mat& depth_u16, double full_scale_mm) {
  require_type(depth_u16, CV_16UC1, "decode_depth_u16", "16-bit single-channel");
  cv::Mat depth_mm;
  depth_u16.convertTo(depth_mm, CV_32F, full_scale_mm / kCodeMax);
  return depth_mm;
}

cv::Mat encode_normals_u16(const cv::Mat& normals_xyz) {
  require_type(normals_xyz, CV_32FC3, "encode_normals_u16", "CV_32FC3 (x, y, z)");
  cv::Mat code(normals_xyz.size(), CV_16UC3);
  const uint16_t zero = to_code(0.0, -1, 1, 0);
  for (int r = 0; r < code.rows; ++r)
    for (int c = 0; c < code.cols; ++c) {
      const cv::Vec3f n = normals_xyz.at<cv::Vec3f>(r, c);
      code.at<cv::Vec3w>(r, c) = cv::Vec3w(to_code(n[2], -1, 1, zero), to_code(n[1], -1, 1, zero),
                                           to_code(n[0], -1, 1, zero));  // B = z, G = y, R = x
    }
  return code;
}

cv::Mat decode_normals_u16(const cv::Mat& normals_bgr_u16) {
  require_type(normals_bgr_u16, CV_16UC3, "decode_normals_u16", "16-bit 3-channel");
  cv::Mat normals(normals_bgr_u16.size(), CV_32FC3);
  for (int r = 0; r < normals.rows; ++r)
    for (int c = 0; c < normals.cols; ++c) {
      const cv::Vec3w b = normals_bgr_u16.at<cv::Vec3w>(r, c);
      normals.at<cv::Vec3f>(r, c) = cv::Vec3f(from_code(b[2], -1, 1), from_code(b[1], -1, 1), from_code(b[0], -1, 1));
    }
  return normals;
}

cv::Mat encode_flow_u16(const cv::Mat& flow_px) {
  require_type(flow_px, CV_32FC2, "encode_flow_u16", "CV_32FC2 (dx, dy)");
  const double s = kC3vdFlowFullScalePx;
  const uint16_t zero = to_code(0.0, -s, s, 0);
  cv::Mat code(flow_px.size(), CV_16UC3);
  for (int r = 0; r < code.rows; ++r)
    for (int c = 0; c < code.cols; ++c) {
      const cv::Vec2f f = flow_px.at<cv::Vec2f>(r, c);
      const bool has_value = std::isfinite(f[0]) && std::isfinite(f[1]);
      code.at<cv::Vec3w>(r, c) = has_value ? cv::Vec3w(0, to_code(f[1], -s, s, zero), to_code(f[0], -s, s, zero))
                                           : cv::Vec3w(kC3vdFlowNoValueB, zero, zero);
    }
  return code;
}

cv::Mat decode_flow_u16(const cv::Mat& flow_bgr_u16) {
  require_type(flow_bgr_u16, CV_16UC3, "decode_flow_u16", "16-bit 3-channel");
  const double s = kC3vdFlowFullScalePx;
  const float no_value = std::numeric_limits<float>::quiet_NaN();
  cv::Mat flow(flow_bgr_u16.size(), CV_32FC2);
  for (int r = 0; r < flow.rows; ++r)
    for (int c = 0; c < flow.cols; ++c) {
      const cv::Vec3w b = flow_bgr_u16.at<cv::Vec3w>(r, c);
      flow.at<cv::Vec2f>(r, c) = b[0] == kC3vdFlowNoValueB ? cv::Vec2f(no_value, no_value)
                                                           : cv::Vec2f(from_code(b[2], -s, s), from_code(b[1], -s, s));
    }
  return flow;
}

cv::Mat read_depth_frame(const std::string& path, int expected_w, int expected_h, double full_scale_mm) {
  const cv::Mat image = read_image(path);  // IMREAD_UNCHANGED: keeps 16 bits and the channel count
  if (image.depth() != CV_16U)
    fail_at(path, 0,
            std::string("is ") + bit_depth_name(image.depth()) + ", expected 16-bit (C3VD depth: 0-65535 = 0-" +
                number_text(full_scale_mm) + " mm)");
  if (image.channels() != 1)
    fail_at(path, 0,
            "has " + std::to_string(image.channels()) + " channels, expected 1 (a grayscale depth frame)");
  if (image.cols != expected_w || image.rows != expected_h)
    fail_at(path, 0,
            "is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", expected " +
                std::to_string(expected_w) + "x" + std::to_string(expected_h));
  return decode_depth_u16(image, full_scale_mm);
}

}  // namespace c3reg
