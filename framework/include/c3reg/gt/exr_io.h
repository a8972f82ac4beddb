// Lossless float frames as OpenEXR (the optional --exr outputs): 32-bit float channels, ZIP compression.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace c3reg::gt {

// channels: (name, CV_32F image), all of one size. Encoded in memory, then written whole under a temporary name
// and renamed (Error naming the file on a full or read-only disk).
void write_exr(const std::string& path, const std::vector<std::pair<std::string, cv::Mat>>& channels);
// Reads one float channel back (Error naming the file and channel when either is missing).
cv::Mat read_exr_channel(const std::string& path, const std::string& channel);

}  // namespace c3reg::gt
