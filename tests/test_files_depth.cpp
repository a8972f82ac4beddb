// Depth estimator `files`: frame i read from FOLDER/PATTERN(i) beside the sequence, in mm of scale_mm.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>
#include <unistd.h>

#include "c3reg/atomic_file.h"
#include "c3reg/c3vd_codec.h"
#include "c3reg/error.h"
#include "files_depth.h"
#include "test_helpers.h"

using c3reg::FilesDepth;
using Catch::Matchers::Contains;

namespace {

// A sequence folder holding depth/0007.png: 40x30, 12.5 mm everywhere, in C3VD's 100 mm encoding.
c3reg::KeyframeInput sequence_with_frame_7() {
  const std::string dir = c3reg_test::scratch_dir("files_depth");
  c3reg::make_dirs(dir + "/depth");
  REQUIRE(cv::imwrite(dir + "/depth/0007.png", c3reg::encode_depth_u16(cv::Mat(30, 40, CV_32F, cv::Scalar(12.5)))));
  c3reg::KeyframeInput keyframe;
  keyframe.frame_index = 7;
  keyframe.sequence_dir = dir;
  keyframe.width_px = 40;
  keyframe.height_px = 30;
  return keyframe;
}

}  // namespace

TEST_CASE("files depth: reads the keyframe's frame relative to the sequence folder", "[files_depth]") {
  const c3reg::KeyframeInput keyframe = sequence_with_frame_7();
  const FilesDepth files("depth", "%04d.png", 100.0);
  CHECK(files.frame_path(keyframe) == keyframe.sequence_dir + "/depth/0007.png");
  const cv::Mat depth_mm = files.estimate(keyframe);
  REQUIRE(depth_mm.type() == CV_32FC1);
  REQUIRE(depth_mm.size() == cv::Size(40, 30));
  CHECK(cv::norm(depth_mm - 12.5, cv::NORM_INF) <= 100.0 / 65535);

  // An absolute folder ignores sequence_dir; scale_mm rescales the codes.
  c3reg::KeyframeInput elsewhere = keyframe;
  elsewhere.sequence_dir = "/nonexistent";
  const FilesDepth absolute(keyframe.sequence_dir + "/depth", "%04d.png", 50.0);
  CHECK(cv::norm(absolute.estimate(elsewhere) - 6.25, cv::NORM_INF) <= 50.0 / 65535);
}

TEST_CASE("files depth: a missing frame names the file it looked for", "[files_depth]") {
  c3reg::KeyframeInput keyframe = sequence_with_frame_7();
  keyframe.frame_index = 8;
  const FilesDepth files("depth", "%04d.png", 100.0);
  REQUIRE_THROWS_WITH(files.estimate(keyframe), Contains(keyframe.sequence_dir + "/depth/0008.png"));
  keyframe.frame_index = 7;
  keyframe.width_px = 41;
  REQUIRE_THROWS_WITH(files.estimate(keyframe), Contains("is 40x30, expected 41x30"));
}

TEST_CASE("files depth: a pattern without exactly one integer conversion is refused", "[files_depth]") {
  for (const char* bad : {"%s.png", "depth.png", "%04d_%04d.png", "%04f.png", "frame%"}) {
    INFO(bad);
    REQUIRE_THROWS_WITH(FilesDepth("depth", bad, 100.0), Contains("pattern") && Contains(bad));
  }
  const FilesDepth escaped("d", "f%%_%03i.png", 100.0);
  c3reg::KeyframeInput keyframe;
  keyframe.frame_index = 7;
  keyframe.sequence_dir = "/seq";
  CHECK(escaped.frame_path(keyframe) == "/seq/d/f%_007.png");
  REQUIRE_THROWS_WITH(FilesDepth("depth", "%04d.png", 0.0), Contains("scale_mm"));
}
