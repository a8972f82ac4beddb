// The edge losses (edge_product, edge_ncc): closed-form values on constant and affine images, least at no shift
// and growing with the shift of a disc's edges, symmetric, only valid pixels count, no NaN without edges.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "c3reg/edges.h"
#include "c3reg/error.h"
#include "depth_images.h"
#include "edge_ncc_loss.h"
#include "edge_product_loss.h"

using c3reg::KeyframeFeatures;
using c3reg_test::all_valid;
using c3reg_test::disc_depth;

namespace {

KeyframeFeatures edge_features(const cv::Mat& depth_mm, const cv::Mat& valid) {
  KeyframeFeatures f;
  c3reg::compute_edge_features(depth_mm, valid, {}, c3reg::kNeedBlurredEdges, &f);
  return f;
}

// Blurred edges of a disc at 25 mm on 45 mm, its centre moved right by shift_px.
KeyframeFeatures shifted_disc(double shift_px, const cv::Mat& valid) {
  return edge_features(disc_depth(valid.cols, valid.rows, 80 + shift_px, 70, 40, 25, 45), valid);
}

KeyframeFeatures constant_image(float value, const cv::Mat& valid) {
  KeyframeFeatures f;
  f.blurred_edges = cv::Mat(valid.size(), CV_32F, cv::Scalar(value));
  f.valid = valid;
  return f;
}

struct NamedLoss {
  std::string name;
  std::shared_ptr<c3reg::Loss> loss;
};

std::vector<NamedLoss> edge_losses() {
  return {{"edge_product", std::make_shared<c3reg::EdgeProductLoss>()},
          {"edge_ncc", std::make_shared<c3reg::EdgeNccLoss>()}};
}

}  // namespace

TEST_CASE("edge losses: least at no shift and growing with the shift of the edges", "[losses]") {
  const cv::Mat valid = all_valid(170, 140);
  const KeyframeFeatures target = shifted_disc(0, valid);
  REQUIRE(cv::countNonZero(target.blurred_edges) > 0);
  for (const NamedLoss& l : edge_losses()) {
    INFO(l.name);
    REQUIRE(l.loss->needs() == c3reg::kNeedBlurredEdges);
    std::vector<double> cost;
    for (double shift : {0, 1, 2, 3, 5, 10}) cost.push_back(l.loss->cost(shifted_disc(shift, valid), target));
    for (std::size_t i = 1; i < cost.size(); ++i) CHECK(cost[i] > cost[i - 1]);
    // Shifted the other way, or vertically, costs the same as shifted by as much to the right (up to digitization).
    CHECK(l.loss->cost(shifted_disc(-3, valid), target) > cost[0]);
    CHECK(l.loss->cost(shifted_disc(-3, valid), target) == Approx(cost[3]).epsilon(0.02));
  }
}

TEST_CASE("edge losses: values at identical inputs", "[losses]") {
  const cv::Mat valid = all_valid(170, 140);
  const KeyframeFeatures f = shifted_disc(0, valid);
  // Product: 1 - mean(E²); NCC: 0.
  double sum_square = 0;
  for (int y = 0; y < f.blurred_edges.rows; ++y)
    for (int x = 0; x < f.blurred_edges.cols; ++x) sum_square += std::pow(double(f.blurred_edges.at<float>(y, x)), 2);
  CHECK(c3reg::EdgeProductLoss().cost(f, f) == Approx(1 - sum_square / f.blurred_edges.total()).epsilon(1e-12));
  CHECK(c3reg::EdgeNccLoss().cost(f, f) == Approx(0).margin(1e-12));
}

TEST_CASE("edge losses: closed forms on constant and affine images", "[losses]") {
  const cv::Mat valid = all_valid(37, 23);  // odd width: exercises the tail of the unrolled loop
  CHECK(c3reg::EdgeProductLoss().cost(constant_image(0.5f, valid), constant_image(0.8f, valid)) == Approx(0.6));

  KeyframeFeatures ramp = constant_image(0, valid);
  for (int y = 0; y < valid.rows; ++y)
    for (int x = 0; x < valid.cols; ++x) ramp.blurred_edges.at<float>(y, x) = 0.01f * ((x * 7 + y * 3) % 50);
  // New Mats: assigning an expression to a copy of ramp would overwrite ramp's shared pixels.
  const cv::Mat affine_edges = ramp.blurred_edges * 0.5 + 0.25, inverted_edges = 1.0 - ramp.blurred_edges;
  KeyframeFeatures affine = ramp, inverted = ramp;
  affine.blurred_edges = affine_edges;
  inverted.blurred_edges = inverted_edges;
  const c3reg::EdgeNccLoss ncc;
  CHECK(ncc.cost(ramp, affine) == Approx(0).margin(1e-9));
  CHECK(ncc.cost(ramp, inverted) == Approx(2).margin(1e-9));
  // A constant image: NCC undefined, cost 1 (uninformative).
  CHECK(ncc.cost(ramp, constant_image(0.3f, valid)) == 1.0);
  CHECK(ncc.cost(constant_image(0.3f, valid), constant_image(0.3f, valid)) == 1.0);
}

TEST_CASE("edge losses: symmetric in rendered and target", "[losses]") {
  const cv::Mat valid = all_valid(170, 140);
  const KeyframeFeatures a = shifted_disc(0, valid);
  const KeyframeFeatures b = edge_features(disc_depth(170, 140, 85, 66, 33, 25, 45), valid);
  for (const NamedLoss& l : edge_losses()) {
    INFO(l.name);
    CHECK(l.loss->cost(a, b) == Approx(l.loss->cost(b, a)).epsilon(1e-14));
    CHECK(l.loss->cost(a, b) > l.loss->cost(a, a));
  }
}

TEST_CASE("edge losses: only pixels valid in both count", "[losses]") {
  const cv::Mat all = all_valid(60, 40);
  cv::Mat left(40, 60, CV_8U, cv::Scalar(0));
  left.colRange(0, 30).setTo(1);
  KeyframeFeatures rendered = constant_image(0.2f, left), target = constant_image(0.2f, all);
  for (int y = 0; y < 40; ++y) rendered.blurred_edges.at<float>(y, 5) = target.blurred_edges.at<float>(y, 5) = 0.9f;
  // Garbage where the rendered mask says the pixel does not count.
  rendered.blurred_edges.colRange(30, 60).setTo(1.0f);
  target.blurred_edges.colRange(30, 60).setTo(0.0f);
  CHECK(c3reg::EdgeNccLoss().cost(rendered, target) == Approx(0).margin(1e-12));
  const double mean_product = (29 * 0.04 + 0.81) / 30;
  CHECK(c3reg::EdgeProductLoss().cost(rendered, target) == Approx(1 - mean_product).epsilon(1e-6));
}

TEST_CASE("edge losses: no edges or no valid pixel gives 1, never NaN", "[losses]") {
  const cv::Mat valid = all_valid(120, 100);
  const KeyframeFeatures flat = edge_features(cv::Mat(100, 120, CV_32F, cv::Scalar(30)), valid);
  REQUIRE(cv::countNonZero(flat.blurred_edges) == 0);
  const KeyframeFeatures disc = edge_features(disc_depth(120, 100, 60, 50, 30, 25, 45), valid);
  const cv::Mat none(100, 120, CV_8U, cv::Scalar(0));
  KeyframeFeatures disc_masked = disc, flat_masked = flat;
  disc_masked.valid = flat_masked.valid = none;
  for (const NamedLoss& l : edge_losses()) {
    INFO(l.name);
    CHECK(l.loss->cost(flat, flat) == 1.0);
    CHECK(l.loss->cost(flat, disc) == 1.0);
    CHECK(l.loss->cost(disc, flat) == 1.0);
    CHECK(l.loss->cost(disc_masked, disc_masked) == 1.0);
  }
}

TEST_CASE("edge losses: a missing or mismatched feature is refused with the loss's name", "[losses]") {
  const KeyframeFeatures a = constant_image(0.1f, all_valid(20, 10));
  const KeyframeFeatures b = constant_image(0.1f, all_valid(21, 10));
  KeyframeFeatures empty;
  empty.valid = a.valid;
  for (const NamedLoss& l : edge_losses()) {
    INFO(l.name);
    CHECK_THROWS_WITH(l.loss->cost(a, b), Catch::Contains(l.name) && Catch::Contains("20x10"));
    CHECK_THROWS_WITH(l.loss->cost(a, empty), Catch::Contains(l.name) && Catch::Contains("not computed"));
  }
}
