// Keyframes chosen for their edges: the information of an edge image about in-plane motion (closed forms on a ramp
// and a centred ring), the D-optimal choice across windows, and choose_keyframes on depth images with and without
// a depth edge.
#include <catch2/catch.hpp>

#include <opencv2/imgproc.hpp>

#include "c3reg/error.h"
#include "c3reg/keyframe_selection.h"
#include "c3reg/run_config.h"
#include "c3reg/sequence_inputs.h"
#include "pinhole_camera.h"

using c3reg::edge_information;
using c3reg::select_keyframes_by_information;

TEST_CASE("edge_information of a ramp has the closed form of a pure x gradient", "[keyframes]") {
  // I = a·u: gx = a everywhere, gy = 0, so J = a·(1, 0, -(v - cy), u - cx) in pixels.
  const int W = 41, H = 31;
  const double a = 0.02;
  cv::Mat ramp(H, W, CV_32F);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) ramp.at<float>(v, u) = static_cast<float>(a * u);
  // Sobel reflects at the border, so only the interior has the ramp's slope; a centred interior keeps the sums
  // symmetric.
  cv::Mat valid(H, W, CV_8U, cv::Scalar(0));
  valid(cv::Rect(1, 1, W - 2, H - 2)).setTo(1);
  const Eigen::Matrix4d info = edge_information(ramp, valid);
  const double cx = 0.5 * (W - 1), cy = 0.5 * (H - 1);
  double n = 0, syy = 0, sxx = 0;
  for (int v = 1; v < H - 1; ++v)
    for (int u = 1; u < W - 1; ++u) n += 1, syy += (v - cy) * (v - cy), sxx += (u - cx) * (u - cx);
  CHECK(info(0, 0) == Approx(a * a * n).epsilon(1e-5));
  CHECK(info(2, 2) == Approx(a * a * syy).epsilon(1e-5));
  CHECK(info(3, 3) == Approx(a * a * sxx).epsilon(1e-5));
  CHECK(std::abs(info(1, 1)) < 1e-12);
  CHECK(std::abs(info(0, 2)) < 1e-6 * info(0, 0));  // Σ (v - cy) = 0 about the centre
  CHECK(std::abs(info(0, 3)) < 1e-6 * info(0, 0));
}

TEST_CASE("a ring about the image centre says nothing about the roll, an off-centre box does", "[keyframes]") {
  const int W = 161, H = 121;
  cv::Mat valid(H, W, CV_8U, cv::Scalar(1));
  auto blurred = [](cv::Mat binary) {
    cv::Mat f;
    binary.convertTo(f, CV_32F, 1.0 / 255);
    cv::GaussianBlur(f, f, cv::Size(0, 0), 2.0);
    return f;
  };
  cv::Mat ring(H, W, CV_8U, cv::Scalar(0));
  cv::circle(ring, cv::Point(80, 60), 40, cv::Scalar(255), 1, cv::LINE_AA);
  const Eigen::Matrix4d ring_info = edge_information(blurred(ring), valid);
  // The ring's gradient is radial: shift and zoom are seen, the roll (tangential motion) is not. Roll and zoom are
  // both motions of a pixel at radius r by r times the angle or scale, so they compare directly; the roll keeps
  // only the digitized circle's small tangential gradients.
  CHECK(ring_info(0, 0) == Approx(ring_info(1, 1)).epsilon(0.05));
  CHECK(ring_info(2, 2) < 0.01 * ring_info(3, 3));
  cv::Mat box(H, W, CV_8U, cv::Scalar(0));
  cv::rectangle(box, cv::Rect(100, 20, 40, 30), cv::Scalar(255), 1, cv::LINE_8);
  const Eigen::Matrix4d box_info = edge_information(blurred(box), valid);
  CHECK(box_info(2, 2) > 0.2 * box_info(3, 3));
  CHECK(box_info.determinant() > 0);
}

TEST_CASE("select_keyframes_by_information takes the set whose information is jointly best", "[keyframes]") {
  // Two windows of 10 frames; candidates in their central three quarters, 1..8 and 11..18.
  auto diag = [](double a, double b, double c, double d) {
    return Eigen::Vector4d(a, b, c, d).asDiagonal().toDenseMatrix();
  };
  int calls = 0;
  auto info = [&](int frame) -> Eigen::Matrix4d {
    ++calls;
    switch (frame) {
      case 3: return diag(10, 10, 0, 10);   // a ring: strong, but blind to the roll
      case 5: return diag(1, 1, 1, 1);      // weak in every direction
      case 14: return diag(10, 10, 0, 10);  // a ring again
      case 16: return diag(5, 5, 5, 5);
      default: return diag(0.01, 0.01, 0.01, 0.01);
    }
  };
  const c3reg::KeyframeSelection s = select_keyframes_by_information(20, 2, 100, info);
  // Alone, frame 5 is window 1's best (a ring has no determinant); beside frame 16, the ring adds more. Two rings
  // (the largest trace) would leave the roll unconstrained.
  CHECK(s.frames == std::vector<int>{3, 16});
  CHECK(s.candidates == std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 11, 12, 13, 14, 15, 16, 17, 18});
  CHECK(calls == 16);  // once per candidate
  CHECK(s.log_det_information == Approx(std::log(15.0 * 15 * 5 * 15)).epsilon(1e-4));
  // Fewer candidates per window: spread evenly over the central part, ends included.
  const auto few = select_keyframes_by_information(20, 2, 3, info);
  CHECK(few.candidates == std::vector<int>{1, 5, 8, 11, 15, 18});
  CHECK(few.frames[0] == 5);  // with frame 3 not offered, the all-round one
  CHECK_THROWS_AS(select_keyframes_by_information(3, 4, 8, info), c3reg::Error);
  CHECK_THROWS_AS(select_keyframes_by_information(20, 0, 8, info), c3reg::Error);
}

TEST_CASE("choose_keyframes with select: edges skips frames whose depth has no edges", "[keyframes]") {
  const auto camera = std::make_shared<const c3reg::PinholeCamera>(160, 120, 120, 120, 79.5, 59.5);
  // A flat wall at 60 mm, and in frames 3 and 15 a box standing out of it to 40 mm, off the image centre.
  auto depth_of = [](int frame) {
    cv::Mat depth(120, 160, CV_32F, cv::Scalar(60));
    if (frame == 3 || frame == 15) depth(cv::Rect(95, 20, 40, 30)).setTo(40);
    return depth;
  };
  c3reg::RunConfig run;
  run.keyframes.K = 2;
  run.registration.scales = {0.5, 1.0};
  run.keyframes.select = "interval";
  CHECK(c3reg::choose_keyframes(run, camera, cv::Mat(), c3reg::FeatureDomain::Depth, 20, depth_of) == std::vector<int>{5, 15});
  run.keyframes.select = "edges";
  CHECK(c3reg::choose_keyframes(run, camera, cv::Mat(), c3reg::FeatureDomain::Depth, 20, depth_of) == std::vector<int>{3, 15});
  // At the finest stage's scale, with a scope mask: the same frames.
  run.registration.scales = {0.25, 0.5};
  cv::Mat mask(120, 160, CV_8U, cv::Scalar(255));
  CHECK(c3reg::choose_keyframes(run, camera, mask, c3reg::FeatureDomain::Depth, 20, depth_of) == std::vector<int>{3, 15});
}
