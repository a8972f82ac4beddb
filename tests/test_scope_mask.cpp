// `c3reg mask`: the scope's mask found from frames whose image region is known (a rounded octagon inside a noisy
// black border, with a lumen that is dark in every frame), and the synthetic sequence's own mask.png.
#include <catch2/catch.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "c3reg/error.h"
#include "c3reg/recording/scope_mask.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;

namespace {

constexpr int kW = 200, kH = 160;

// An octagon with rounded corners, as the Olympus image area: the intersection of a rectangle, a "diamond" and
// a circle.
cv::Mat known_region() {
  cv::Mat region(kH, kW, CV_8U, cv::Scalar(0));
  const double cx = 0.5 * (kW - 1), cy = 0.5 * (kH - 1);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const double x = u - cx, y = v - cy;
      if (std::abs(x) <= 88 && std::abs(y) <= 70 && std::abs(x) + std::abs(y) <= 135 && std::hypot(x, y) <= 100)
        region.at<uint8_t>(v, u) = 255;
    }
  return region;
}

// Textured tissue inside, a black lumen near the centre in every frame, and compression-like noise (0-8) in the
// border with a bright speck in a few frames.
cv::Mat synthetic_frame(const cv::Mat& region, int frame, std::mt19937* rng) {
  std::uniform_int_distribution<int> tissue(35, 230), border(0, 8);
  cv::Mat frame_bgr(kH, kW, CV_8UC3);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) {
      const bool inside = region.at<uint8_t>(v, u) != 0;
      // Red tissue: little green and blue, so only the red channel says it is lit.
      const int r = inside ? tissue(*rng) : border(*rng);
      frame_bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uint8_t>(r / 6), static_cast<uint8_t>(r / 5), static_cast<uint8_t>(r));
    }
  cv::circle(frame_bgr, cv::Point(100 + frame % 5, 80 - frame % 3), 22, cv::Scalar(2, 2, 3), cv::FILLED);
  if (frame % 7 == 0) frame_bgr.at<cv::Vec3b>(5, 5 + frame) = cv::Vec3b(200, 200, 200);
  return frame_bgr;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  return static_cast<double>(cv::countNonZero(a & b)) / cv::countNonZero(a | b);
}

// A sequence folder of synthetic frames with a config c3reg can load (the pinhole camera only gives the size).
std::string write_sequence(const c3reg_test::TempDir& dir, int frames) {
  std::filesystem::create_directories(dir / "rgb");
  const cv::Mat region = known_region();
  std::mt19937 rng(5);
  for (int f = 0; f < frames; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "%04d.png", f);
    cv::imwrite(dir / ("rgb/" + std::string(name)), synthetic_frame(region, f, &rng));
  }
  c3reg_test::write_file(dir / "config.yaml",
                         "sequence: {mesh: none.obj}\ncamera: {plugin: pinhole, width_px: 200, height_px: 160}\n");
  return dir / "config.yaml";
}

}  // namespace

TEST_CASE("scope mask: the known rounded octagon, its dark lumen kept, border noise ignored", "[mask]") {
  const cv::Mat region = known_region();
  std::mt19937 rng(3);
  c3reg::ScopeMaskSettings settings;
  settings.erode_px = 0;
  c3reg::ScopeMaskBuilder builder(settings, 20);
  for (int f = 0; f < 20; ++f) builder.add_frame(synthetic_frame(region, f, &rng));
  CHECK(builder.rank() == 2);
  const cv::Mat mask = builder.mask();
  REQUIRE(mask.type() == CV_8U);
  REQUIRE(mask.size() == region.size());
  CHECK(cv::countNonZero(mask != region) == 0);
  CHECK(mask.at<uint8_t>(80, 100) == 255);  // the lumen, black in every frame

  // Erosion by 2 px: every pixel more than 2.5 px inside the region stays, none within 1.5 px of its edge does.
  settings.erode_px = 2;
  c3reg::ScopeMaskBuilder eroded(settings, 20);
  rng.seed(3);
  for (int f = 0; f < 20; ++f) eroded.add_frame(synthetic_frame(region, f, &rng));
  const cv::Mat mask2 = eroded.mask();
  cv::Mat distance;
  cv::distanceTransform(region, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  CHECK(cv::countNonZero((distance > 2.5f) & (mask2 == 0)) == 0);
  CHECK(cv::countNonZero((distance <= 1.5f) & (mask2 != 0)) == 0);
  CHECK(iou(mask2, region) > 0.95);
}

TEST_CASE("scope mask: frames spread over the video, the maximum alone would take a bright speck", "[mask]") {
  CHECK(c3reg::spread_frame_indices(100, 5) == std::vector<int>{0, 25, 50, 74, 99});
  CHECK(c3reg::spread_frame_indices(3, 50) == std::vector<int>{0, 1, 2});
  CHECK(c3reg::spread_frame_indices(7, 1) == std::vector<int>{0});
  // A speck next to the region, bright in one frame of ten, joins it under the maximum but not under the rank.
  cv::Mat frame(40, 40, CV_8U, cv::Scalar(0));
  frame(cv::Rect(10, 10, 20, 20)).setTo(100);
  c3reg::ScopeMaskSettings settings;
  settings.erode_px = 0;
  c3reg::ScopeMaskBuilder builder(settings, 10);
  for (int f = 0; f < 10; ++f) {
    cv::Mat with_speck = frame.clone();
    if (f == 4) with_speck.at<uint8_t>(20, 30) = 250;
    builder.add_frame(with_speck);
  }
  CHECK(builder.rank() == 1);  // 10 % of 10 frames: the maximum
  CHECK(builder.mask().at<uint8_t>(20, 30) == 255);
  settings.rank_fraction = 0.2;
  c3reg::ScopeMaskBuilder ranked(settings, 10);
  for (int f = 0; f < 10; ++f) {
    cv::Mat with_speck = frame.clone();
    if (f == 4) with_speck.at<uint8_t>(20, 30) = 250;
    ranked.add_frame(with_speck);
  }
  CHECK(ranked.rank() == 2);
  CHECK(ranked.mask().at<uint8_t>(20, 30) == 0);
  CHECK(cv::countNonZero(ranked.mask()) == 400);
  // All black: nothing to find, said so.
  c3reg::ScopeMaskBuilder black(settings, 1);
  black.add_frame(cv::Mat::zeros(10, 10, CV_8U));
  CHECK_THROWS_WITH(black.mask(), Contains("no pixel is brighter than the threshold 20"));
}

TEST_CASE("c3reg mask: writes the config's mask, refuses to overwrite it, and names a frame of the wrong size", "[mask]") {
  c3reg_test::TempDir dir("mask_cli");
  const std::string config = write_sequence(dir, 12);
  auto r = c3reg_test::run_c3reg("mask " + config + " --erode 0");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("wrote " + (dir / "mask.png")));
  const cv::Mat region = known_region();
  const cv::Mat written = cv::imread(dir / "mask.png", cv::IMREAD_UNCHANGED);
  REQUIRE(written.type() == CV_8U);
  CHECK(cv::countNonZero(written != region) == 0);
  CHECK_THAT(r.output, Contains(c3reg::number_text(100.0 * cv::countNonZero(region) / region.total(), 4) + " %"));

  // A second run does not replace it, unless asked to.
  const auto before = std::filesystem::last_write_time(dir / "mask.png");
  r = c3reg_test::run_c3reg("mask " + config);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir / "mask.png") && Contains("--overwrite"));
  CHECK(std::filesystem::last_write_time(dir / "mask.png") == before);
  r = c3reg_test::run_c3reg("mask " + config + " --overwrite --erode 3 --out " + (dir / "eroded.png"));
  CHECK(r.exit_code == 0);
  CHECK(cv::countNonZero(cv::imread(dir / "eroded.png", cv::IMREAD_UNCHANGED)) < cv::countNonZero(region));

  // The last frame (always sampled) of another size.
  cv::imwrite(dir / "rgb/0012.png", cv::Mat(80, 100, CV_8UC3, cv::Scalar(50, 50, 50)));
  r = c3reg_test::run_c3reg("mask " + config + " --out " + (dir / "other.png"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir / "rgb/0012.png") && Contains("100x80") && Contains("200x160"));
  CHECK_FALSE(std::filesystem::exists(dir / "other.png"));
}

TEST_CASE("c3reg mask: the synthetic sequence's frames give back its mask.png", "[mask]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir dir("mask_fixture");
  const auto r = c3reg_test::run_c3reg("mask " + seq + "/config.yaml --erode 0 --out " + (dir / "mask.png"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const cv::Mat truth = cv::imread(seq + "/mask.png", cv::IMREAD_UNCHANGED) != 0;
  const cv::Mat found = cv::imread(dir / "mask.png", cv::IMREAD_UNCHANGED);
  REQUIRE(found.size() == truth.size());
  INFO("IoU " << iou(found, truth) << ", " << cv::countNonZero(found != truth) << " pixels differ");
  CHECK(iou(found, truth) > 0.99);
}
