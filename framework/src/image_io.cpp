// Image files in and out, with located errors and atomic writes.
#include "c3reg/image_io.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"

namespace c3reg {

cv::Mat read_image(const std::string& path) {
  if (!path_exists(path)) fail(path + ": no such file");
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) fail(path + ": not a readable image (expected PNG, TIFF or JPEG)");
  return image;
}

cv::Mat read_rgb_frame(const std::string& path, int expected_width, int expected_height, const std::string& size_origin) {
  cv::Mat image = read_image(path);
  if (image.cols != expected_width || image.rows != expected_height)
    fail(path + ": frame is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", expected " +
         std::to_string(expected_width) + "x" + std::to_string(expected_height) + " (" + size_origin + ")");
  if (image.depth() == CV_16U) image.convertTo(image, CV_8U, 1.0 / 257.0);
  if (image.depth() != CV_8U) fail(path + ": expected an 8- or 16-bit image");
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
