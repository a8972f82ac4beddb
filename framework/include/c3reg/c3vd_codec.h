// C3VD's image encodings (paper, "Dataset"): depth along the camera z-axis 0-100 mm as 16-bit grayscale;
// surface normals (camera frame) x/y/z in R/G/B, ±1 -> 0-65535; optical flow x/y in R/G, ±20 px -> 0-65535.
// The encoders return images in OpenCV's BGR channel order, so cv::imwrite stores x in the file's R channel.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace c3reg {

constexpr double kC3vdDepthFullScaleMm = 100.0;  // depth of code 65535
constexpr double kC3vdFlowFullScalePx = 20.0;    // codes 0 and 65535 are -20 and +20 px

// CV_32FC1 or CV_64FC1 depth (mm) -> CV_16UC1: clamped to [0, full_scale_mm] and rounded; non-finite -> 0.
cv::Mat encode_depth_u16(const cv::Mat& depth_mm, double full_scale_mm = kC3vdDepthFullScaleMm);
// CV_16UC1 -> CV_32FC1 mm.
cv::Mat decode_depth_u16(const cv::Mat& depth_u16, double full_scale_mm = kC3vdDepthFullScaleMm);

// CV_32FC3 normals with channels (x, y, z) -> CV_16UC3 in BGR order (channel 0 = z, 2 = x). Clamped to ±1.
cv::Mat encode_normals_u16(const cv::Mat& normals_xyz);
// CV_16UC3 in BGR order (as cv::imread gives) -> CV_32FC3 with channels (x, y, z).
cv::Mat decode_normals_u16(const cv::Mat& normals_bgr_u16);

// CV_32FC2 flow (dx, dy) px -> CV_16UC3 in BGR order (R = dx, G = dy, B = 0), clamped to ±20 px. A pixel with no
// value (NaN: no surface, or its point is hidden or outside the previous frame) gets B = 65535 and R = G = 32768,
// zero motion, so a reader that ignores B sees no motion there rather than a false one.
constexpr uint16_t kC3vdFlowNoValueB = 65535;
cv::Mat encode_flow_u16(const cv::Mat& flow_px);
// CV_16UC3 in BGR order -> CV_32FC2 (dx, dy) px; NaN where B marks no value.
cv::Mat decode_flow_u16(const cv::Mat& flow_bgr_u16);

// Reads a C3VD-style depth frame (16-bit single-channel PNG/TIFF, read with cv::IMREAD_UNCHANGED) and returns
// CV_32FC1 mm (code 65535 = full_scale_mm). Throws Error naming the file when it is missing or undecodable, not
// expected_w x expected_h, not 16-bit or not single-channel.
cv::Mat read_depth_frame(const std::string& path, int expected_w, int expected_h,
                         double full_scale_mm = kC3vdDepthFullScaleMm);

}  // namespace c3reg
