// Image reading and writing with errors that name the file and say what was expected.
#pragma once

#include <opencv2/core.hpp>
#include <string>

namespace c3reg {

// cv::imread with IMREAD_UNCHANGED; Error naming the file when it is missing or not an image. A PNG's chunk
// structure is checked first (png_structure.h), so a truncated or corrupt one is one Error naming the file, the byte
// and the chunk, and libpng never prints its own.
cv::Mat read_image(const std::string& path);
// Reads an 8-bit colour frame (grey is expanded) and checks its size against the camera's.
cv::Mat read_rgb_frame(const std::string& path, int expected_width, int expected_height,
                       const std::string& size_origin = "the camera's size");
// A decoded frame as 8-bit BGR (16-bit scaled, grey and BGRA converted); Error naming `name` for another depth.
cv::Mat as_bgr8(cv::Mat image, const std::string& name);
// Writes through a temporary file renamed into place; Error naming the file on failure.
void write_image(const std::string& path, const cv::Mat& image);

}  // namespace c3reg
