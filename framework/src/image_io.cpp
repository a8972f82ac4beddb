// Image files in and out, with located errors and atomic writes.
#include "c3reg/image_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <fstream>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/png_structure.h"

namespace c3reg {

namespace {

// The whole file when it starts like a PNG, else nothing (other formats are left to OpenCV's reader as they were).
std::vector<unsigned char> png_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path + ": cannot open the image file");
  unsigned char head[4] = {};
  in.read(reinterpret_cast<char*>(head), sizeof head);
  if (!starts_like_png(head, static_cast<std::size_t>(in.gcount()))) return {};
  in.clear();
  in.seekg(0, std::ios::end);
  std::vector<unsigned char> bytes(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!in) fail(path + ": read error");
  return bytes;
}

}  // namespace

cv::Mat read_image(const std::string& path) {
  if (!path_exists(path)) fail(path + ": no such file");
  // A PNG's structure is ours to check first: libpng would print its own line on stderr for a truncated or
  // corrupt file (and name no file) before OpenCV returned an empty image.
  const std::vector<unsigned char> png = png_bytes(path);
  if (!png.empty()) check_png_structure(path, png.data(), png.size());
  cv::Mat image = png.empty() ? cv::imread(path, cv::IMREAD_UNCHANGED) : cv::imdecode(png, cv::IMREAD_UNCHANGED);
  if (image.empty()) fail(path + ": not a readable image (expected PNG, TIFF or JPEG)");
  return image;
}

cv::Mat read_rgb_frame(const std::string& path, int expected_width, int expected_height, const std::string& size_origin) {
  cv::Mat image = read_image(path);
  if (image.cols != expected_width || image.rows != expected_height)
    fail(path + ": frame is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", expected " +
         std::to_string(expected_width) + "x" + std::to_string(expected_height) + " (" + size_origin + ")");
  return as_bgr8(image, path);
}

cv::Mat as_bgr8(cv::Mat image, const std::string& name) {
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257.0);
  if (image.depth() != CV_8U) fail(name + ": expected an 8- or 16-bit image");
  if (image.channels() == 1) cv::cvtColor(image, image, cv::COLOR_GRAY2BGR);
  if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2BGR);
  return image;
}

void write_image(const std::string& path, const cv::Mat& image) {
  // Encode in memory, then write whole: a failed encode or a full disk never leaves a truncated image behind.
  std::string ext = path.substr(path.find_last_of('.') == std::string::npos ? path.size() : path.find_last_of('.'));
  std::vector<uchar> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(ext, image, bytes);
  } catch (const cv::Exception& e) {
    fail(path + ": cannot encode image: " + e.what());
  }
  if (!ok) fail(path + ": cannot encode image as '" + ext + "'");
  AtomicFile file(path);
  file.write(std::string(bytes.begin(), bytes.end()));
  file.commit();
}

}  // namespace c3reg
