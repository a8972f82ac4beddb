// Edge features of analytic depth frames: where Canny puts the contours of a disc, a step and a ramp, the log-depth
// scale invariance, the blurred profile, and the valid mask.
#include <catch2/catch.hpp>

#include <cmath>
#include <thread>

#include "c3reg/edges.h"
#include "c3reg/error.h"
#include "depth_images.h"

using c3reg::EdgeSettings;
using c3reg::KeyframeFeatures;
using c3reg_test::all_valid;
using c3reg_test::disc_depth;
using c3reg_test::ramp_depth;
using c3reg_test::step_depth;

namespace {

const unsigned kAll = c3reg::kNeedDepth | c3reg::kNeedEdges | c3reg::kNeedBlurredEdges;

KeyframeFeatures features(const cv::Mat& depth_mm, const cv::Mat& valid, const EdgeSettings& settings = {}) {
  KeyframeFeatures f;
  c3reg::compute_edge_features(depth_mm, valid, settings, kAll, &f);
  return f;
}

int differing_pixels(const cv::Mat& a, const cv::Mat& b) { return cv::countNonZero(a != b); }

int nonzero_outside(const cv::Mat& image, const cv::Mat& valid) {
  cv::Mat outside = image.clone();
  outside.setTo(0, valid);
  return cv::countNonZero(outside);
}

}  // namespace

TEST_CASE("edges: a disc in front of a background gives its circle within 1 px", "[edges]") {
  const double cx = 100.3, cy = 95.6, radius = 50;
  const cv::Mat depth = disc_depth(200, 190, cx, cy, radius, 20, 40);
  const KeyframeFeatures f = features(depth, all_valid(200, 190));
  REQUIRE(f.edges.type() == CV_8U);

  REQUIRE(cv::countNonZero(f.edges > 1) == 0);  // binary 0/1
  int count = 0;
  for (int y = 0; y < f.edges.rows; ++y)
    for (int x = 0; x < f.edges.cols; ++x) {
      if (!f.edges.at<uchar>(y, x)) continue;
      ++count;
      // The contour runs between the last pixel centre inside (distance <= R) and the first outside.
      CHECK(std::abs(std::hypot(x - cx, y - cy) - radius) <= 1.0);
    }
  // Closed: every direction has an edge pixel within 1 px of the circle.
  for (int k = 0; k < 360; ++k) {
    const double a = k * 3.14159265358979 / 180;
    const int u = static_cast<int>(std::lround(cx + radius * std::cos(a)));
    const int v = static_cast<int>(std::lround(cy + radius * std::sin(a)));
    CHECK(cv::countNonZero(f.edges(cv::Rect(u - 1, v - 1, 3, 3))) > 0);
  }
  // Thin: a one-pixel digital circle has between 4·sqrt(2)·R (8-connected) and 8·R (4-connected) pixels.
  CHECK(count >= 5.5 * radius);
  CHECK(count <= 8.0 * radius);
}

TEST_CASE("edges: a vertical step is one column, a smooth ramp has none", "[edges]") {
  // The Sobel normalization per aperture keeps the thresholds' meaning: same answers for 3, 5 and 7.
  for (int aperture : {3, 5, 7}) {
    INFO("aperture " << aperture);
    EdgeSettings settings;
    settings.aperture = aperture;
    const KeyframeFeatures step = features(step_depth(120, 80, 60, 25, 35), all_valid(120, 80), settings);
    const int column = cv::countNonZero(step.edges.col(59)) > 0 ? 59 : 60;  // either side of the jump
    CHECK(cv::countNonZero(step.edges.col(column)) == 80);
    CHECK(cv::countNonZero(step.edges) == 80);

    // 20 -> 80 mm over 120 px is far steeper than a colon wall: log depth changes by at most 0.025 per pixel.
    const KeyframeFeatures ramp = features(ramp_depth(120, 80, 20, 80), all_valid(120, 80), settings);
    CHECK(cv::countNonZero(ramp.edges) == 0);
    CHECK(cv::countNonZero(ramp.blurred_edges) == 0);
  }
  // The same jump as the step, but spread over 20 px, is no edge either.
  cv::Mat soft = step_depth(120, 80, 60, 25, 35);
  for (int x = 50; x < 70; ++x) soft.col(x).setTo(25 + 10 * (x - 49) / 21.0f);
  CHECK(cv::countNonZero(features(soft, all_valid(120, 80)).edges) == 0);
}

TEST_CASE("edges: on log depth a global depth scale leaves the edges unchanged", "[edges]") {
  cv::Mat depth = disc_depth(160, 120, 70, 60, 30, 20, 40);
  depth.colRange(120, 160).setTo(60);                        // a step
  ramp_depth(160, 20, 30, 70).copyTo(depth.rowRange(0, 20));  // and a ramp
  const cv::Mat valid = all_valid(160, 120);
  const KeyframeFeatures base = features(depth, valid);
  REQUIRE(cv::countNonZero(base.edges) > 100);
  const cv::Mat scaled_depth = depth * 1.15;
  const KeyframeFeatures scaled = features(scaled_depth, valid);
  CHECK(differing_pixels(scaled.edges, base.edges) == 0);
  CHECK(cv::norm(scaled.blurred_edges, base.blurred_edges, cv::NORM_INF) == 0);

  // Without the log a weak step (25 -> 29.5 mm: 2.25 mm/px) crosses the high threshold once scaled (2.59 mm/px).
  EdgeSettings linear;
  linear.log_depth = false;
  linear.canny_low = 1.0;
  linear.canny_high = 2.5;
  const cv::Mat weak = step_depth(60, 40, 30, 25, 29.5f);
  const cv::Mat weak_scaled = weak * 1.15;
  CHECK(cv::countNonZero(features(weak, all_valid(60, 40), linear).edges) == 0);
  CHECK(cv::countNonZero(features(weak_scaled, all_valid(60, 40), linear).edges) == 40);
}

TEST_CASE("edges: no hit reads as max depth, and depth is clamped there", "[edges]") {
  const cv::Mat valid = all_valid(120, 100);
  const KeyframeFeatures far = features(disc_depth(120, 100, 60, 50, 30, 20, 100), valid);
  const KeyframeFeatures no_hit = features(disc_depth(120, 100, 60, 50, 30, 20, 0), valid);
  const KeyframeFeatures beyond = features(disc_depth(120, 100, 60, 50, 30, 20, 250), valid);
  REQUIRE(cv::countNonZero(far.edges) > 100);
  CHECK(differing_pixels(no_hit.edges, far.edges) == 0);
  CHECK(differing_pixels(beyond.edges, far.edges) == 0);
  // The depth handed to depth losses keeps its zeros.
  CHECK(no_hit.depth_mm.at<float>(0, 0) == 0.0f);
}

TEST_CASE("edges: a blurred straight edge has the Gaussian profile and peaks at 1", "[edges]") {
  for (double sigma : {1.0, 2.0, 3.5}) {
    EdgeSettings settings;
    settings.sigma_px = sigma;
    const KeyframeFeatures f = features(step_depth(100, 80, 50, 25, 35), all_valid(100, 80), settings);
    REQUIRE(cv::countNonZero(f.edges) == 80);
    const int column = cv::countNonZero(f.edges.col(49)) > 0 ? 49 : 50;
    const int radius = static_cast<int>(std::ceil(3 * sigma));  // the kernel is cut at 3σ
    for (int d = -12; d <= 12; ++d) {
      const double expected = std::abs(d) <= radius ? std::exp(-0.5 * d * d / (sigma * sigma)) : 0.0;
      CHECK(f.blurred_edges.at<float>(40, column + d) == Approx(expected).margin(1e-6));
    }
  }
  // Two edges 3 px apart overlap above 1 before the clamp.
  cv::Mat ridge = step_depth(100, 80, 50, 25, 35);
  ridge.colRange(53, 100).setTo(25);
  const KeyframeFeatures f = features(ridge, all_valid(100, 80));
  double lo, hi;
  cv::minMaxLoc(f.blurred_edges, &lo, &hi);
  CHECK(lo >= 0.0);
  CHECK(hi == 1.0);
  // No blur: the binary map itself.
  EdgeSettings sharp;
  sharp.sigma_px = 0;
  const KeyframeFeatures g = features(ridge, all_valid(100, 80), sharp);
  cv::Mat edges_as_float;
  g.edges.convertTo(edges_as_float, CV_32F);
  CHECK(cv::norm(g.blurred_edges, edges_as_float, cv::NORM_INF) == 0);
}

TEST_CASE("edges: nothing outside the valid mask, and the scope border gives no edge", "[edges]") {
  // As the renderer gives it: depth 30 inside a circular scope mask, 0 (no depth) outside.
  const cv::Mat scope = disc_depth(160, 140, 80, 70, 60, 1, 0) != 0;
  cv::Mat depth(140, 160, CV_32F, cv::Scalar(0));
  depth.setTo(30, scope);

  const KeyframeFeatures unmasked = features(depth, all_valid(160, 140));
  REQUIRE(cv::countNonZero(unmasked.edges) > 6 * 60);  // the whole border circle is there without the mask

  const cv::Mat valid = c3reg::make_valid_mask(scope, EdgeSettings().border_erosion_px);
  const KeyframeFeatures masked = features(depth, valid);
  CHECK(cv::countNonZero(masked.edges) == 0);
  CHECK(cv::countNonZero(masked.blurred_edges) == 0);

  // A step across the scope: its edge survives inside valid only, and so does its blur.
  depth.colRange(80, 160).setTo(50);
  depth.setTo(0, ~scope);
  const KeyframeFeatures step = features(depth, valid);
  CHECK(cv::countNonZero(step.edges) > 90);
  CHECK(nonzero_outside(step.edges, valid) == 0);
  CHECK(nonzero_outside(step.blurred_edges, valid) == 0);
  CHECK(step.valid.data == valid.data);
}

TEST_CASE("make_valid_mask: erodes the scope by a disc, not from the image border", "[edges]") {
  const cv::Mat scope = disc_depth(200, 200, 100, 100, 80, 1, 0) != 0;
  const cv::Mat valid = c3reg::make_valid_mask(scope, 5);
  REQUIRE(valid.type() == CV_8U);
  double lo, hi;
  cv::minMaxLoc(valid, &lo, &hi);
  CHECK(hi == 1.0);
  for (int k = 0; k < 8; ++k) {
    const double a = k * 0.785398;
    CHECK(valid.at<uchar>(cvRound(100 + 73.5 * std::sin(a)), cvRound(100 + 73.5 * std::cos(a))) == 1);
    CHECK(valid.at<uchar>(cvRound(100 + 76.5 * std::sin(a)), cvRound(100 + 76.5 * std::cos(a))) == 0);
  }
  // A full-frame scope stays full: beyond the image is no discontinuity.
  CHECK(cv::countNonZero(c3reg::make_valid_mask(cv::Mat(50, 60, CV_8U, cv::Scalar(255)), 5)) == 50 * 60);
  CHECK_THROWS_AS(c3reg::make_valid_mask(scope, -1), c3reg::Error);
}

TEST_CASE("edges: fills only what is needed and reuses the output buffers", "[edges]") {
  const cv::Mat depth = disc_depth(80, 60, 40, 30, 20, 20, 40);
  const cv::Mat valid = all_valid(80, 60);
  KeyframeFeatures f;
  c3reg::compute_edge_features(depth, valid, {}, c3reg::kNeedDepth, &f);
  CHECK(f.edges.empty());
  CHECK(f.blurred_edges.empty());
  CHECK(f.depth_mm.data == depth.data);
  c3reg::compute_edge_features(depth, valid, {}, c3reg::kNeedEdges, &f);
  CHECK(!f.edges.empty());
  CHECK(f.blurred_edges.empty());
  c3reg::compute_edge_features(depth, valid, {}, c3reg::kNeedBlurredEdges, &f);
  const uchar* edges_buffer = f.edges.data;
  const uchar* blurred_buffer = f.blurred_edges.data;
  c3reg::compute_edge_features(depth * 1.5, valid, {}, c3reg::kNeedBlurredEdges, &f);
  CHECK(f.edges.data == edges_buffer);
  CHECK(f.blurred_edges.data == blurred_buffer);
}

TEST_CASE("edges: concurrent calls give the serial answers", "[edges]") {
  // Each thread has its own scratch; two sizes make a shared scratch fail loudly.
  const cv::Mat depth_a = disc_depth(90, 70, 40, 30, 20, 20, 40), depth_b = step_depth(130, 50, 70, 25, 60);
  const KeyframeFeatures serial_a = features(depth_a, all_valid(90, 70));
  const KeyframeFeatures serial_b = features(depth_b, all_valid(130, 50));
  int wrong_a = 0, wrong_b = 0;
  auto run = [](const cv::Mat& depth, const KeyframeFeatures& expected, int* wrong) {
    KeyframeFeatures f;
    const cv::Mat valid = all_valid(depth.cols, depth.rows);
    for (int i = 0; i < 50; ++i) {
      c3reg::compute_edge_features(depth, valid, {}, kAll, &f);
      *wrong += cv::norm(f.blurred_edges, expected.blurred_edges, cv::NORM_INF) != 0;
    }
  };
  std::thread ta(run, std::cref(depth_a), std::cref(serial_a), &wrong_a);
  std::thread tb(run, std::cref(depth_b), std::cref(serial_b), &wrong_b);
  ta.join();
  tb.join();
  CHECK(wrong_a == 0);
  CHECK(wrong_b == 0);
}

TEST_CASE("edges: bad settings and inputs are refused with the field's name", "[edges]") {
  const cv::Mat depth = disc_depth(40, 30, 20, 15, 8, 20, 40);
  const cv::Mat valid = all_valid(40, 30);
  KeyframeFeatures f;
  auto refused = [&](const EdgeSettings& s, const char* field) {
    try {
      c3reg::compute_edge_features(depth, valid, s, kAll, &f);
    } catch (const c3reg::Error& e) {
      return std::string(e.what()).find(field) != std::string::npos;
    }
    return false;
  };
  EdgeSettings s;
  s.sigma_px = -1;
  CHECK(refused(s, "sigma_px"));
  s = {};
  s.canny_high = 0.01;
  CHECK(refused(s, "canny_high"));
  s = {};
  s.aperture = 4;
  CHECK(refused(s, "aperture"));
  s = {};
  s.max_depth_mm = 0;
  CHECK(refused(s, "max_depth_mm"));
  CHECK_THROWS_AS(c3reg::compute_edge_features(depth, all_valid(41, 30), {}, kAll, &f), c3reg::Error);
  cv::Mat depth_64f;
  depth.convertTo(depth_64f, CV_64F);
  CHECK_THROWS_AS(c3reg::compute_edge_features(depth_64f, valid, {}, kAll, &f), c3reg::Error);
}

TEST_CASE("intensity edges: a shadow step is one column, exposure and slow falloff change nothing", "[edges]") {
  // A fold's rim against the darker wall behind it: intensity 0.75 -> 0.15 (ratio 5, log step 1.61, 0.80 per
  // pixel for the normalized Sobel, above the high threshold 0.7).
  const cv::Mat valid = all_valid(120, 80);
  const cv::Mat step = step_depth(120, 80, 60, 0.75f, 0.15f);  // the helper only fills two values
  KeyframeFeatures f;
  c3reg::compute_intensity_edge_features(step, valid, {}, c3reg::kNeedEdges | c3reg::kNeedBlurredEdges, &f);
  CHECK(cv::countNonZero(f.edges) == 80);
  CHECK(f.depth_mm.empty());
  // Exposure is a gain: an offset of the log, so the edges are the same pixels.
  KeyframeFeatures brighter;
  const cv::Mat step_bright = step * 2.5;
  c3reg::compute_intensity_edge_features(step_bright, valid, {}, c3reg::kNeedEdges, &brighter);
  CHECK(differing_pixels(brighter.edges, f.edges) == 0);
  // A texture-like weak step (ratio 1.3, log 0.26 over one pixel) stays below the thresholds.
  KeyframeFeatures weak;
  c3reg::compute_intensity_edge_features(step_depth(120, 80, 60, 0.5f, 0.65f), valid, {}, c3reg::kNeedEdges, &weak);
  CHECK(cv::countNonZero(weak.edges) == 0);
  // The light's falloff across the image (inverse square from 20 to 80 mm) is smooth: no edge.
  cv::Mat falloff(80, 120, CV_32F);
  for (int x = 0; x < 120; ++x) {
    const float r = 20.f + 60.f * x / 119.f;
    falloff.col(x).setTo(400.f / (r * r));
  }
  KeyframeFeatures smooth;
  c3reg::compute_intensity_edge_features(falloff, valid, {}, c3reg::kNeedEdges, &smooth);
  CHECK(cv::countNonZero(smooth.edges) == 0);
  // Black (or no hit) is clamped at one 8-bit step, so the log stays finite and an unlit frame has no edges.
  KeyframeFeatures black;
  c3reg::compute_intensity_edge_features(cv::Mat::zeros(80, 120, CV_32F), valid, {}, c3reg::kNeedBlurredEdges, &black);
  CHECK(cv::countNonZero(black.blurred_edges) == 0);
  CHECK_THROWS_AS(c3reg::compute_intensity_edge_features(cv::Mat::zeros(80, 120, CV_8U), valid, {}, c3reg::kNeedEdges, &f),
                  c3reg::Error);
}
