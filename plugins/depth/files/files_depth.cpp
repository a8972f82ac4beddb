// Target depth read from files beside the sequence (see files_depth.h).
#include "files_depth.h"

#include <cctype>
#include <cstdio>

#include "c3reg/atomic_file.h"
#include "c3reg/c3vd_codec.h"
#include "c3reg/error.h"

namespace c3reg {
namespace {

// True when pattern has exactly one conversion, an integer one (flags, width, precision allowed), and any other
// '%' is an escaped "%%".
bool is_frame_index_pattern(const std::string& pattern) {
  int conversions = 0;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') continue;
    if (++i < pattern.size() && pattern[i] == '%') continue;
    while (i < pattern.size() && std::string("-+ 0#").find(pattern[i]) != std::string::npos) ++i;
    while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i]))) ++i;
    if (i < pattern.size() && pattern[i] == '.') {
      ++i;
      while (i < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[i]))) ++i;
    }
    if (i >= pattern.size() || (pattern[i] != 'd' && pattern[i] != 'i')) return false;
    ++conversions;
  }
  return conversions == 1;
}

}  // namespace

FilesDepth::FilesDepth(std::string folder, std::string pattern, double scale_mm)
    : folder_(std::move(folder)), pattern_(std::move(pattern)), scale_mm_(scale_mm) {
  if (!is_frame_index_pattern(pattern_))
    fail("depth_estimator files: pattern = \"" + pattern_ +
         "\": must contain exactly one integer conversion for the frame index, like %04d (write %% for a '%')");
  if (!(scale_mm_ > 0)) fail("depth_estimator files: scale_mm = " + std::to_string(scale_mm_) + ": must be > 0");
}

std::string FilesDepth::frame_path(const KeyframeInput& keyframe) const {
  char name[4096];
  const int n = std::snprintf(name, sizeof name, pattern_.c_str(), keyframe.frame_index);
  if (n < 0 || n >= static_cast<int>(sizeof name))
    fail("depth_estimator files: pattern \"" + pattern_ + "\" gives a file name that is too long");
  return join_path(join_path(keyframe.sequence_dir, folder_), name);
}

cv::Mat FilesDepth::estimate(const KeyframeInput& keyframe) const {
  return read_depth_frame(frame_path(keyframe), keyframe.width_px, keyframe.height_px, scale_mm_);
}

}  // namespace c3reg
