// Omnidirectional calibration (`c3reg calibrate omni`): recovery of a known omni camera from synthetic corners and
// from rendered checkerboard images, and refusal of unusable input.
#include <catch2/catch.hpp>

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/recording/omni_calibration.h"
#include "olympus_cf_hq190l.h"
#include "omni_camera.h"
#include "test_helpers.h"

using c3reg::BoardGrid;
using c3reg::OmniCamera;
using c3reg::OmniIntrinsics;
using Catch::Matchers::Contains;

namespace {

namespace oly = c3reg::olympus_cf_hq190l;
constexpr double kPi = 3.14159265358979323846;

// The Olympus CF-HQ190L resampled by `scale`: pixel p of the small image sees what pixel (p + 0.5) / scale - 0.5
// of the full one sees, so a_k scales by scale^(1 - k).
OmniIntrinsics olympus_scaled(double scale) {
  OmniIntrinsics k;
  k.width_px = static_cast<int>(std::lround(oly::kWidthPx * scale));
  k.height_px = static_cast<int>(std::lround(oly::kHeightPx * scale));
  k.cx = (oly::kCxPx + 0.5) * scale - 0.5, k.cy = (oly::kCyPx + 0.5) * scale - 0.5;
  k.a0 = oly::kA0 * scale, k.a2 = oly::kA2 / scale, k.a3 = oly::kA3 / (scale * scale);
  k.a4 = oly::kA4 / (scale * scale * scale);
  k.c = oly::kC, k.d = oly::kD, k.e = oly::kE;
  return k;
}

std::unique_ptr<c3reg::CameraModel> make_omni(const OmniIntrinsics& k) {
  return std::make_unique<OmniCamera>(k.width_px, k.height_px, k.cx, k.cy, k.a0, k.a2, k.a3, k.a4, k.c, k.d, k.e);
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

// Seeded board poses near_mm-far_mm in front, centred within 45 deg of the axis, tilted up to
// 40 deg, at any spin, with every corner inside the image by `margin_px`.
std::vector<Eigen::Isometry3d> board_poses(const c3reg::CameraModel& camera, const BoardGrid& board, int count,
                                           unsigned seed, double near_mm = 20, double far_mm = 60,
                                           double margin_px = 4) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  const std::vector<Eigen::Vector3d> X = board.points_mm();
  const Eigen::Vector3d centre_b((board.cols - 1) * board.square_mm / 2, (board.rows - 1) * board.square_mm / 2, 0);
  std::vector<Eigen::Isometry3d> poses;
  while (static_cast<int>(poses.size()) < count) {
    const double theta = 45 * kPi / 180 * std::sqrt(uni(rng)), phi = 2 * kPi * uni(rng);
    const Eigen::Vector3d dir(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
    const double distance = near_mm + (far_mm - near_mm) * uni(rng);
    const Eigen::Matrix3d look = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), dir).toRotationMatrix();
    const double tilt = 40 * kPi / 180 * uni(rng), tilt_axis = 2 * kPi * uni(rng), spin = 2 * kPi * uni(rng);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = look * rotation(Eigen::Vector3d(std::cos(tilt_axis), std::sin(tilt_axis), 0), tilt) *
                 rotation(Eigen::Vector3d::UnitZ(), spin);
    T.translation() = distance * dir - T.linear() * centre_b;
    bool inside = true;
    for (const Eigen::Vector3d& p : X) {
      Eigen::Vector2d px;
      inside = inside && camera.project(T * p, &px) && px.x() >= margin_px && px.y() >= margin_px &&
               px.x() <= camera.width_px() - 1 - margin_px && px.y() <= camera.height_px() - 1 - margin_px;
    }
    if (inside) poses.push_back(T);
  }
  return poses;
}

std::vector<std::vector<cv::Point2f>> project_corners(const c3reg::CameraModel& camera, const BoardGrid& board,
                                                      const std::vector<Eigen::Isometry3d>& poses, double noise_px,
                                                      unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, noise_px);
  std::vector<std::vector<cv::Point2f>> views;
  for (const Eigen::Isometry3d& T : poses) {
    std::vector<cv::Point2f> corners;
    for (const Eigen::Vector3d& p : board.points_mm()) {
      Eigen::Vector2d px;
      REQUIRE(camera.project(T * p, &px));
      corners.emplace_back(static_cast<float>(px.x() + (noise_px > 0 ? noise(rng) : 0.0)),
                           static_cast<float>(px.y() + (noise_px > 0 ? noise(rng) : 0.0)));
    }
    views.push_back(corners);
  }
  return views;
}

// Largest pixel distance, over a grid of pixels where `counts` holds, between each pixel and where
// the fitted camera projects the true camera's ray for it, after the best rotation of the rays (Kabsch). The
// rotation is the model's near-gauge: a turn by eps about the optical axis changes A to about
// [[c + d eps, d - c eps], [e + eps, 1]], so d - eps, e + eps fit the corners as well as d, e (to second order)
// once every board pose turns with it; only the camera up to that turn is observable.
double max_projection_difference_px(const c3reg::CameraModel& truth, const c3reg::CameraModel& fitted,
                                    const std::function<bool(double u, double v)>& counts) {
  std::vector<Eigen::Vector2d> pixels;
  std::vector<Eigen::Vector3d> true_rays;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (int v = 0; v < truth.height_px(); v += 8)
    for (int u = 0; u < truth.width_px(); u += 8) {
      if (!counts(u, v)) continue;
      Eigen::Vector3d ray, fitted_ray;
      REQUIRE(truth.unproject(Eigen::Vector2d(u, v), &ray));
      REQUIRE(fitted.unproject(Eigen::Vector2d(u, v), &fitted_ray));
      H += fitted_ray * ray.transpose();
      pixels.emplace_back(u, v);
      true_rays.push_back(ray);
    }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) R = svd.matrixU() * Eigen::Vector3d(1, 1, -1).asDiagonal() * svd.matrixV().transpose();
  double worst = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    Eigen::Vector2d px;
    REQUIRE(fitted.project(R * true_rays[i], &px));
    worst = std::max(worst, (px - pixels[i]).norm());
  }
  return worst;
}

// The board seen through `camera`: each pixel's n x n sub-pixel rays meet the board plane; black squares where
// floor(X / s) + floor(Y / s) is even inside the board's squares, white elsewhere (and where the ray misses).
cv::Mat render_board(const c3reg::CameraModel& camera, const BoardGrid& board, const Eigen::Isometry3d& T_cam_board,
                     int n) {
  const Eigen::Matrix3d Rt = T_cam_board.linear().transpose();
  const Eigen::Vector3d origin_b = -Rt * T_cam_board.translation();
  cv::Mat image(camera.height_px(), camera.width_px(), CV_8U);
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) {
      int black = 0;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          Eigen::Vector3d ray;
          if (!camera.unproject(Eigen::Vector2d(u - 0.5 + (i + 0.5) / n, v - 0.5 + (j + 0.5) / n), &ray)) continue;
          const Eigen::Vector3d d = Rt * ray;
          const double lambda = -origin_b.z() / d.z();
          if (!(lambda > 0)) continue;
          const Eigen::Vector3d X = origin_b + lambda * d;
          const double x = std::floor(X.x() / board.square_mm), y = std::floor(X.y() / board.square_mm);
          if (x < -1 || y < -1 || x > board.cols - 1 || y > board.rows - 1) continue;
          black += (static_cast<long>(x + y) % 2 == 0);
        }
      image.at<uint8_t>(v, u) = static_cast<uint8_t>(std::lround(255.0 * (n * n - black) / (n * n)));
    }
  return image;
}

// One rendered PNG per pose in `dir` (3x3 supersampled); their paths as shell words.
std::string write_board_images(const c3reg_test::TempDir& dir, const c3reg::CameraModel& camera,
                               const BoardGrid& board, const std::vector<Eigen::Isometry3d>& poses) {
  std::string images;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const std::string path = dir / ("board" + std::to_string(i) + ".png");
    REQUIRE(cv::imwrite(path, render_board(camera, board, poses[i], 3)));
    images += " " + path;
  }
  return images;
}

struct Recovery {
  c3reg::OmniCalibration result;
  double max_difference_px;
  double covered_radius_px = 0, max_difference_disc_px = 0;
};

Recovery recover(const OmniIntrinsics& truth_k, double noise_px, unsigned seed) {
  const std::unique_ptr<c3reg::CameraModel> truth = make_omni(truth_k);
  const BoardGrid board{9, 7, 3.0};
  const std::vector<Eigen::Isometry3d> poses = board_poses(*truth, board, 14, seed);
  const auto views = project_corners(*truth, board, poses, noise_px, seed + 100);
  Recovery r{c3reg::calibrate_omni(views, board, truth_k.width_px, truth_k.height_px, make_omni), 0, 0};
  // Where the corners were (within 10 px of one): elsewhere the polynomial is extrapolated or interpolated over
  // gaps, as in any checkerboard fit. Also over the whole disc the corners reached, for the record.
  const std::unique_ptr<c3reg::CameraModel> fitted = make_omni(r.result.refined);
  r.max_difference_px = max_projection_difference_px(*truth, *fitted, [&](double u, double v) {
    for (const auto& view : views)
      for (const cv::Point2f& p : view)
        if (std::hypot(p.x - u, p.y - v) < 10) return true;
    return false;
  });
  for (const auto& view : views)
    for (const cv::Point2f& p : view)
      r.covered_radius_px = std::max(r.covered_radius_px, std::hypot(p.x - truth_k.cx, p.y - truth_k.cy));
  r.max_difference_disc_px = max_projection_difference_px(
      *truth, *fitted, [&](double u, double v) { return std::hypot(u - truth_k.cx, v - truth_k.cy) <= r.covered_radius_px; });
  return r;
}

}  // namespace

TEST_CASE("omni calibration: noise-free corners give the true camera back", "[omnicalib]") {
  const OmniIntrinsics truth = olympus_scaled(0.5);
  const Recovery r = recover(truth, 0.0, 7);
  const c3reg::OmniCalibration& c = r.result;
  std::printf("noise 0: init mean %.3f px, refined mean %.2e px, max projection difference %.2e px, cx %.4f cy %.4f "
              "a0 %.4f (true %.4f %.4f %.4f), d + e %.3g (true %.3g), %d iterations\n",
              c.initial_stats.mean_px, c.stats.mean_px, r.max_difference_px, c.refined.cx, c.refined.cy, c.refined.a0,
              truth.cx, truth.cy, truth.a0, c.refined.d + c.refined.e, truth.d + truth.e, c.refine_iterations);
  CHECK(c.stats.valid);
  CHECK(c.stats.count == 14 * 63);
  CHECK(c.stats.mean_px < 1e-3);
  CHECK(r.max_difference_px < 1e-2);
  CHECK(c.refined.cx == Approx(truth.cx).margin(1e-3));
  CHECK(c.refined.cy == Approx(truth.cy).margin(1e-3));
  CHECK(c.refined.a0 == Approx(truth.a0).epsilon(1e-5));
  // d and e only up to the turn about the axis (see max_projection_difference_px); their sum is observable.
  CHECK(c.refined.d + c.refined.e == Approx(truth.d + truth.e).margin(1e-5));
  CHECK(c.refined.c == Approx(truth.c).margin(1e-5));
  // The linear initialization (centre at the image centre, A = I) is a start, not an answer.
  CHECK(c.initial_stats.valid);
  CHECK(c.initial_stats.mean_px > c.stats.mean_px);
}

TEST_CASE("omni calibration: with noisy corners the error is the noise and the camera is recovered", "[omnicalib]") {
  const OmniIntrinsics truth = olympus_scaled(0.5);
  for (double noise : {0.1, 0.2}) {
    const Recovery r = recover(truth, noise, 11);
    const c3reg::OmniCalibration& c = r.result;
    // The 2D error of a Gaussian (sigma per axis) has mean sigma sqrt(pi / 2); fitting 9 + 6·14 parameters to
    // 2·63·14 coordinates removes sqrt(1 - 93 / 1764) of it.
    const double expected = noise * std::sqrt(kPi / 2) * std::sqrt(1 - 93.0 / 1764);
    std::printf("noise %.1f: init mean %.3f px, refined mean %.4f px (expected %.4f), max projection difference "
                "%.3f px near the corners, %.3f px for rho < %.0f px, cx %.3f cy %.3f a0 %.3f (true %.3f %.3f %.3f)\n",
                noise, c.initial_stats.mean_px, c.stats.mean_px, expected, r.max_difference_px, r.max_difference_disc_px,
                r.covered_radius_px, c.refined.cx,
                c.refined.cy, c.refined.a0, truth.cx, truth.cy, truth.a0);
    CHECK(c.stats.mean_px > 0.9 * expected);
    CHECK(c.stats.mean_px < 1.1 * expected);
    CHECK(r.max_difference_px < 0.5);
    CHECK(std::abs(c.refined.cx - truth.cx) < 1.0);
    CHECK(std::abs(c.refined.cy - truth.cy) < 1.0);
    CHECK(c.refined.a0 == Approx(truth.a0).epsilon(0.01));
  }
}

TEST_CASE("omni calibration: the CLI calibrates from rendered checkerboard images", "[omnicalib]") {
  c3reg_test::TempDir dir("omnicalib");
  const OmniIntrinsics truth = olympus_scaled(0.5);
  const std::unique_ptr<c3reg::CameraModel> camera = make_omni(truth);
  const BoardGrid board{9, 7, 3.0};
  const std::vector<Eigen::Isometry3d> poses = board_poses(*camera, board, 6, 3, 20, 40, 25);
  const std::string images = write_board_images(dir, *camera, board, poses);
  const auto start = std::chrono::steady_clock::now();
  const c3reg_test::RunResult run =
      c3reg_test::run_c3reg("calibrate omni" + images + " --board 9x7 --square 3 --out " + (dir / "camera.yaml"));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(run.output);
  REQUIRE(run.exit_code == 0);
  std::printf("calibrate omni on %zu rendered %dx%d images: %.2f s\n%s", poses.size(), truth.width_px,
              truth.height_px, seconds, run.output.c_str());
  const double views = c3reg_test::output_field(run.output, "views");
  CHECK(views >= 5);
  CHECK(c3reg_test::output_field(run.output, "mean reprojection error") < 0.3);

  const YAML::Node section = c3reg::load_yaml_file(dir / "camera.yaml", "camera")["camera"];
  REQUIRE(section.IsMap());
  CHECK(section["plugin"].as<std::string>() == "omni");
  CHECK(section["stretch_convention"].as<std::string>() == "paper");
  c3reg::Registry& registry = c3reg_test::test_registry();
  const c3reg::ComponentInfo& info = registry.require(c3reg::ComponentKind::Camera, "omni");
  const std::unique_ptr<c3reg::CameraModel> loaded =
      registry.create<c3reg::CameraModel>("omni", c3reg::default_params(info, section));
  CHECK(loaded->width_px() == truth.width_px);
  CHECK(loaded->height_px() == truth.height_px);
  // OpenCV's corners on these renders are good to ~0.05-0.1 px, a few to 2 px at the periphery. Over pose seeds
  // 1-7 the centre came within 0.56 px and a0 within 0.19 % (this seed: 0.05 px, 0.16 px, 0.01 %); the tolerances
  // leave twice that.
  CHECK(std::abs(section["cx"].as<double>() - truth.cx) < 1.0);
  CHECK(std::abs(section["cy"].as<double>() - truth.cy) < 1.0);
  CHECK(section["a0"].as<double>() == Approx(truth.a0).epsilon(0.004));

  // An existing output is kept without --overwrite.
  const c3reg_test::RunResult again =
      c3reg_test::run_c3reg("calibrate omni" + images + " --board 9x7 --square 3 --out " + (dir / "camera.yaml"));
  CHECK(again.exit_code == 1);
  CHECK_THAT(again.output, Contains("camera.yaml: exists; pass --overwrite"));
}

TEST_CASE("omni calibration: unusable input is skipped or refused", "[omnicalib]") {
  c3reg_test::TempDir dir("omnicalib_bad");
  const OmniIntrinsics truth = olympus_scaled(0.25);
  const std::unique_ptr<c3reg::CameraModel> camera = make_omni(truth);
  const BoardGrid board{9, 7, 3.0};
  const std::vector<Eigen::Isometry3d> poses = board_poses(*camera, board, 2, 5, 20, 35, 15);
  const std::string images = write_board_images(dir, *camera, board, poses);
  const std::string blank = dir / "blank.png";
  REQUIRE(cv::imwrite(blank, cv::Mat(truth.height_px, truth.width_px, CV_8U, cv::Scalar(200))));
  const c3reg_test::RunResult run =
      c3reg_test::run_c3reg("calibrate omni" + images + " " + blank + " --board 9x7 --square 3 --out " + (dir / "c.yaml"));
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.output, Contains(blank + ": no 9x7 board found; skipped"));
  CHECK_THAT(run.output, Contains("the 9x7 board was found in 2 of 3 images; at least 3 views are needed"));
  CHECK_FALSE(c3reg::path_exists(dir / "c.yaml"));

  const c3reg_test::RunResult bad_board = c3reg_test::run_c3reg("calibrate omni" + images + " --board 9by7 --square 3");
  CHECK(bad_board.exit_code == 1);
  CHECK_THAT(bad_board.output, Contains("--board '9by7': expected two integers >= 2 as AxB"));

  const c3reg_test::RunResult bad_size =
      c3reg_test::run_c3reg("calibrate omni" + images + " --board 9x7 --square 3 --size 640x480");
  CHECK(bad_size.exit_code == 1);
  CHECK_THAT(bad_size.output, Contains("expected 640x480 (--size)"));

  // The algorithm itself refuses too few views.
  const auto views = project_corners(*camera, board, poses, 0, 1);
  CHECK_THAT(c3reg_test::error_of([&] { c3reg::calibrate_omni(views, board, truth.width_px, truth.height_px, make_omni); }),
             Contains("2 usable views; at least 3 are needed"));
}
