// The paper's baseline losses (Table 3) on closed-form cases: depth L1/L2 of an offset and of missed pixels, NCC and
// GC blind to the target's scale and offset, GC of a ramp, edge L1/L2 of constant maps, DICE of two half-overlapping
// squares. The properties every loss shares (least at identical inputs, blind outside valid, thread-safe) are
// checked for all of them by the conformance test.
#include <catch2/catch.hpp>

#include "depth_images.h"
#include "depth_losses.h"
#include "edge_pixelwise_losses.h"

using c3reg::KeyframeFeatures;
using c3reg_test::all_valid;

namespace {

KeyframeFeatures depth_features(const cv::Mat& depth, const cv::Mat& valid) {
  KeyframeFeatures f;
  f.depth_mm = depth;
  f.valid = valid;
  return f;
}

KeyframeFeatures edge_map(const cv::Mat& blurred, const cv::Mat& valid) {
  KeyframeFeatures f;
  f.blurred_edges = blurred;
  f.valid = valid;
  return f;
}

}  // namespace

TEST_CASE("depth L1 and L2: an offset, and missed pixels read as the no-hit depth", "[losses]") {
  const cv::Mat valid = all_valid(40, 30);
  const c3reg::DepthL1Loss l1(100);
  const c3reg::DepthL2Loss l2(100);
  const auto rendered = depth_features(cv::Mat(30, 40, CV_32F, cv::Scalar(30.f)), valid);
  const auto target = depth_features(cv::Mat(30, 40, CV_32F, cv::Scalar(32.f)), valid);
  CHECK(l1.cost(rendered, target) == Approx(2.0));
  CHECK(l2.cost(rendered, target) == Approx(4.0));
  // Left half missed (0): it reads as 100 mm against a 40 mm target; right half 30 mm.
  const auto half_missed = depth_features(c3reg_test::step_depth(40, 30, 20, 0.f, 30.f), valid);
  const auto target40 = depth_features(cv::Mat(30, 40, CV_32F, cv::Scalar(40.f)), valid);
  CHECK(l1.cost(half_missed, target40) == Approx((60.0 + 10.0) / 2));
  CHECK(l2.cost(half_missed, target40) == Approx((3600.0 + 100.0) / 2));
  CHECK(l1.cost(target40, target40) == 0.0);
}

TEST_CASE("depth NCC and GC: blind to the target's scale and offset, GC of a ramp is one half", "[losses]") {
  const cv::Mat valid = all_valid(120, 90);
  const cv::Mat disc = c3reg_test::disc_depth(120, 90, 60, 45, 25, 25, 45);
  cv::Mat scaled;
  disc.convertTo(scaled, CV_32F, 1.3, 2.0);  // a network's depth: 30 % too far, 2 mm offset
  const c3reg::DepthNccLoss ncc(100);
  const c3reg::DepthGcLoss gc(100);
  const auto rendered = depth_features(disc, valid), target = depth_features(scaled, valid);
  CHECK(ncc.cost(rendered, target) == Approx(0.0).margin(1e-9));
  CHECK(gc.cost(rendered, target) == Approx(0.0).margin(1e-9));
  const auto shifted = depth_features(c3reg_test::disc_depth(120, 90, 64, 45, 25, 25, 45), valid);
  CHECK(ncc.cost(shifted, target) > 0.05);
  CHECK(gc.cost(shifted, target) > 0.05);
  // A ramp along x: its x-derivatives correlate perfectly, its y-derivatives are zero (NCC undefined, counted 0).
  const cv::Mat ramp = c3reg_test::ramp_depth(120, 90, 20, 60);
  CHECK(gc.cost(depth_features(ramp, valid), depth_features(ramp, valid)) == Approx(0.5));
}

TEST_CASE("edge L1, L2 and DICE: constant maps and two half-overlapping squares", "[losses]") {
  const cv::Mat valid = all_valid(40, 30);
  const auto a = edge_map(cv::Mat(30, 40, CV_32F, cv::Scalar(0.2f)), valid);
  const auto b = edge_map(cv::Mat(30, 40, CV_32F, cv::Scalar(0.5f)), valid);
  CHECK(c3reg::EdgeL1Loss().cost(a, b) == Approx(0.3));
  CHECK(c3reg::EdgeL2Loss().cost(a, b) == Approx(0.09));
  cv::Mat square_a(30, 40, CV_32F, cv::Scalar(0.f)), square_b(30, 40, CV_32F, cv::Scalar(0.f));
  square_a(cv::Rect(5, 5, 10, 10)).setTo(0.9f);
  square_b(cv::Rect(10, 5, 10, 10)).setTo(0.9f);  // 50 of 100 pixels shared
  const c3reg::EdgeDiceLoss dice(0.5);
  CHECK(dice.cost(edge_map(square_a, valid), edge_map(square_b, valid)) == Approx(0.5));
  CHECK(dice.cost(edge_map(square_a, valid), edge_map(square_a, valid)) == 0.0);
  const cv::Mat none(30, 40, CV_32F, cv::Scalar(0.f));
  CHECK(dice.cost(edge_map(none, valid), edge_map(square_a, valid)) == 1.0);
  CHECK(dice.cost(edge_map(none, valid), edge_map(none, valid)) == 0.0);
  // Below the threshold is no edge: at 0.95 neither square counts.
  CHECK(c3reg::EdgeDiceLoss(0.95).cost(edge_map(square_a, valid), edge_map(square_b, valid)) == 0.0);
}
