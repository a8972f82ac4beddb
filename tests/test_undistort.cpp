// `c3reg undistort`: the omni -> pinhole remap table against both camera models in closed form, each image kind's
// resampling (ray-coded images, z-depth planes and occluding edges, flow of a known rotation), and the command on
// the synthetic sequence, whose pinhole config renders the same ground truth as the resampled omni render.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "c3reg/c3vd_codec.h"
#include "c3reg/camera_model.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/gt/rendergt.h"
#include "c3reg/plugin.h"
#include "c3reg/recording/undistort.h"
#include "c3reg/run_config.h"
#include "olympus_cf_hq190l.h"
#include "omni_camera.h"
#include "pinhole_camera.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

using c3reg::PinholeIntrinsics;
using c3reg::UndistortMap;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

namespace oly = c3reg::olympus_cf_hq190l;
const double kPi = 3.14159265358979323846;

std::shared_ptr<const c3reg::CameraModel> olympus() {
  return std::make_shared<c3reg::OmniCamera>(oly::kWidthPx, oly::kHeightPx, oly::kCxPx, oly::kCyPx, oly::kA0, oly::kA2,
                                             oly::kA3, oly::kA4, oly::kC, oly::kD, oly::kE);
}
std::shared_ptr<const c3reg::CameraModel> small_olympus() {  // 338x270, as the synthetic fixture
  return std::make_shared<c3reg::ScaledCamera>(olympus(), 0.25);
}

double bilinear(const cv::Mat& m, const Eigen::Vector2d& p) {
  const int x0 = static_cast<int>(std::floor(p.x())), y0 = static_cast<int>(std::floor(p.y()));
  const double ax = p.x() - x0, ay = p.y() - y0;
  auto at = [&](int y, int x) { return static_cast<double>(m.at<float>(y, x)); };
  return (1 - ay) * ((1 - ax) * at(y0, x0) + ax * at(y0, x0 + 1)) + ay * ((1 - ax) * at(y0 + 1, x0) + ax * at(y0 + 1, x0 + 1));
}

// The image of omni camera `omni` whose pixels hold their own ray (x, y, z).
cv::Mat ray_image(const c3reg::CameraModel& omni) {
  cv::Mat image(omni.height_px(), omni.width_px(), CV_32FC3, cv::Scalar::all(0));
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u) {
      Eigen::Vector3d ray;
      if (omni.unproject(Eigen::Vector2d(u, v), &ray)) image.at<cv::Vec3f>(v, u) = cv::Vec3f(ray.x(), ray.y(), ray.z());
    }
  return image;
}

double angle_rad(const cv::Vec3f& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d x(a[0], a[1], a[2]);
  return std::atan2(x.cross(b).norm(), x.dot(b));
}

}  // namespace

TEST_CASE("undistort: pinhole intrinsics from the field of view, as the pinhole plugin projects", "[undistort]") {
  const PinholeIntrinsics p = PinholeIntrinsics::from_horizontal_fov(90, 640, 512);
  CHECK(p.fx == Approx(320).epsilon(1e-12));
  CHECK(p.fy == p.fx);
  CHECK(p.cx == 319.5);
  CHECK(p.cy == 255.5);
  // The outer edges of the first and last columns are ±45 degrees from the axis.
  CHECK(std::atan2(-p.ray(Eigen::Vector2d(-0.5, p.cy)).x(), p.ray(Eigen::Vector2d(-0.5, p.cy)).z()) ==
        Approx(kPi / 4).epsilon(1e-12));
  const c3reg::PinholeCamera plugin(p.width_px, p.height_px, p.fx, p.fy, p.cx, p.cy);
  Eigen::Vector2d a, b;
  const Eigen::Vector3d X(3, -7, 40);
  REQUIRE(p.project(X, &a));
  REQUIRE(plugin.project(X, &b));
  CHECK((a - b).norm() < 1e-12);
  CHECK_FALSE(p.project(Eigen::Vector3d(1, 1, -1), &a));
  CHECK_THROWS_WITH(PinholeIntrinsics::from_horizontal_fov(180, 640, 512), Contains("must be in (0, 180) degrees"));
  CHECK_THROWS_WITH(PinholeIntrinsics::from_horizontal_fov(0, 640, 512), Contains("must be in (0, 180) degrees"));
}

TEST_CASE("undistort: the remap table sends a 3D point's pinhole pixel to its omni pixel (Olympus, 640x512)", "[undistort]") {
  const auto omni = olympus();
  const PinholeIntrinsics pinhole = PinholeIntrinsics::from_horizontal_fov(100, 640, 512);
  const UndistortMap map(omni, cv::Mat(), pinhole);
  // Every pixel of a 100 degree pinhole lies inside the Olympus image (about 120 degrees across its width).
  CHECK(cv::countNonZero(map.valid()) == 640 * 512);
  CHECK(map.max_round_trip_error_px() < 1e-3);

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(-1, 1);
  double worst_px = 0;
  int tested = 0;
  while (tested < 2000) {
    const Eigen::Vector2d p_guess((uniform(rng) + 1) * 319 + 0.5, (uniform(rng) + 1) * 255 + 0.5);
    const Eigen::Vector3d X = pinhole.ray(p_guess) * (20 + 30 * (uniform(rng) + 1));
    Eigen::Vector2d p, q;
    REQUIRE(pinhole.project(X, &p));
    REQUIRE(omni->project(X, &q));
    const Eigen::Vector2d table(bilinear(map.source_x(), p), bilinear(map.source_y(), p));
    worst_px = std::max(worst_px, (table - q).norm());
    ++tested;
  }
  INFO("worst table error " << worst_px << " px");
  CHECK(worst_px < 0.01);
}

TEST_CASE("undistort: an image of rays resamples to the pinhole pixels' rays, outside the mask is black", "[undistort]") {
  const auto omni = small_olympus();
  const PinholeIntrinsics pinhole = PinholeIntrinsics::from_horizontal_fov(140, 161, 129);
  // A mask that cuts the image's left quarter.
  cv::Mat mask(omni->height_px(), omni->width_px(), CV_8U, cv::Scalar(255));
  mask.colRange(0, omni->width_px() / 4).setTo(0);
  const UndistortMap map(omni, mask, pinhole);
  const cv::Mat rays = ray_image(*omni);
  const cv::Mat linear = map.linear(rays), nearest = map.nearest(rays);
  double worst_linear = 0;
  int valid = 0, invalid_black = 0, invalid = 0, nearest_wrong = 0, validity_wrong = 0;
  for (int v = 0; v < pinhole.height_px; ++v)
    for (int u = 0; u < pinhole.width_px; ++u) {
      const Eigen::Vector3d expected = pinhole.ray(Eigen::Vector2d(u, v));
      Eigen::Vector2d q;
      REQUIRE(omni->project(expected, &q));
      const long iu = std::lround(q.x()), iv = std::lround(q.y());
      const bool should_be_valid = iu >= omni->width_px() / 4 && iu < omni->width_px() && iv >= 0 && iv < omni->height_px();
      const bool is_valid = map.valid().at<uint8_t>(v, u) != 0;
      validity_wrong += is_valid != should_be_valid;
      if (is_valid) {
        ++valid;
        // The nearest pixel's own ray, exactly.
        nearest_wrong += nearest.at<cv::Vec3f>(v, u) != rays.at<cv::Vec3f>(iv, iu);
        // Bilinear, away from the mask's edge where it mixes in the black the mask leaves: within a small part of
        // the angle one omni pixel spans there (cv::remap's 1/32 px steps, and the ray field's curvature).
        if (q.x() > omni->width_px() / 4 + 1 && q.y() > 0 && q.y() < omni->height_px() - 1 && q.x() < omni->width_px() - 1) {
          Eigen::Vector3d r0, r1;
          REQUIRE(omni->unproject(q, &r0));
          REQUIRE(omni->unproject(q + Eigen::Vector2d(1, 0), &r1));
          const double pixel_rad = std::atan2(r0.cross(r1).norm(), r0.dot(r1));
          worst_linear = std::max(worst_linear, angle_rad(linear.at<cv::Vec3f>(v, u), expected) / pixel_rad);
        }
      } else {
        ++invalid;
        invalid_black += linear.at<cv::Vec3f>(v, u) == cv::Vec3f(0, 0, 0) && nearest.at<cv::Vec3f>(v, u) == cv::Vec3f(0, 0, 0);
      }
    }
  CHECK(validity_wrong == 0);
  CHECK(nearest_wrong == 0);
  CHECK(valid > 0.3 * pinhole.width_px * pinhole.height_px);
  CHECK(invalid > 0.1 * pinhole.width_px * pinhole.height_px);
  CHECK(invalid_black == invalid);
  INFO("worst bilinear error " << worst_linear << " of the local pixel angle");
  CHECK(worst_linear < 0.05);
  // A mask (or an occlusion frame) comes out 0/255 and inside the valid region.
  const cv::Mat m = map.mask(mask);
  CHECK(cv::countNonZero(m != map.valid()) == 0);
}

TEST_CASE("undistort: z-depth is the same in both cameras: a plane stays exact, an occluding edge is not blended", "[undistort]") {
  const auto omni = small_olympus();
  const PinholeIntrinsics pinhole = PinholeIntrinsics::from_horizontal_fov(110, 161, 129);
  const UndistortMap map(omni, cv::Mat(), pinhole);
  const int W = omni->width_px(), H = omni->height_px();
  cv::Mat plane(H, W, CV_32F, cv::Scalar(50)), tilted(H, W, CV_32F), step(H, W, CV_32F);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      Eigen::Vector3d r;
      REQUIRE(omni->unproject(Eigen::Vector2d(u, v), &r));
      // Plane z = 50 + 0.3 x: the ray's point t r has z = t r_z with t r_z = 50 + 0.3 t r_x.
      tilted.at<float>(v, u) = static_cast<float>(50 * r.z() / (r.z() - 0.3 * r.x()));
      // A fold at 20 mm over the left half, the wall at 60 mm behind it; a hole (no hit) at the top.
      step.at<float>(v, u) = v < 40 ? 0.0f : u < W / 2 ? 20.0f : 60.0f;
    }
  const cv::Mat d_plane = map.depth(plane), d_tilted = map.depth(tilted), d_step = map.depth(step);
  double worst_plane = 0, worst_tilted = 0;
  int mixed = 0, valid = 0;
  for (int v = 0; v < pinhole.height_px; ++v)
    for (int u = 0; u < pinhole.width_px; ++u) {
      if (!map.valid().at<uint8_t>(v, u)) {
        CHECK(d_plane.at<float>(v, u) == 0);
        continue;
      }
      ++valid;
      worst_plane = std::max(worst_plane, std::abs(d_plane.at<float>(v, u) - 50.0));
      const double qx = map.source_x().at<float>(v, u), qy = map.source_y().at<float>(v, u);
      if (qx < 0 || qy < 0 || qx > W - 1 || qy > H - 1) continue;  // the edge pixels fall back to nearest
      const Eigen::Vector3d s = pinhole.ray(Eigen::Vector2d(u, v));
      const double z = 50 * s.z() / (s.z() - 0.3 * s.x());
      worst_tilted = std::max(worst_tilted, std::abs(d_tilted.at<float>(v, u) - z) / z);
      const float d = d_step.at<float>(v, u);
      mixed += !(d == 0 || d == 20 || d == 60);
    }
  CHECK(valid > 0.9 * pinhole.width_px * pinhole.height_px);
  CHECK(worst_plane < 1e-5);
  INFO("worst tilted-plane error " << worst_tilted << " of the depth");
  CHECK(worst_tilted < 5e-4);  // bilinear on the curved z-depth of a plane seen through the omni pixels
  CHECK(mixed == 0);
  CHECK(cv::countNonZero(d_step == 0) > 0);
}

TEST_CASE("undistort: the flow of a known camera rotation maps to the pinhole camera's flow", "[undistort]") {
  const auto omni = small_olympus();
  const PinholeIntrinsics pinhole = PinholeIntrinsics::from_horizontal_fov(100, 161, 129);
  const UndistortMap map(omni, cv::Mat(), pinhole);
  // The previous camera is the current one turned by 2 degrees about y and 1 about x: a ray r of the current camera
  // is R r in the previous one, whatever the depth.
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(2 * kPi / 180, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(1 * kPi / 180, Eigen::Vector3d::UnitX())).toRotationMatrix();
  const int W = omni->width_px(), H = omni->height_px();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  cv::Mat flow(H, W, CV_32FC2, cv::Scalar::all(nan));
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      Eigen::Vector3d r;
      Eigen::Vector2d q;
      if (v < H / 2 - 10 && v > H / 2 - 20) continue;  // a band without value
      if (omni->unproject(Eigen::Vector2d(u, v), &r) && omni->project(R * r, &q))
        flow.at<cv::Vec2f>(v, u) = cv::Vec2f(static_cast<float>(q.x() - u), static_cast<float>(q.y() - v));
    }
  const cv::Mat mapped = map.flow(flow);
  double worst = 0;
  std::vector<double> errors;
  int with_value = 0, without = 0;
  for (int v = 0; v < pinhole.height_px; ++v)
    for (int u = 0; u < pinhole.width_px; ++u) {
      const cv::Vec2f f = mapped.at<cv::Vec2f>(v, u);
      Eigen::Vector2d p;
      const bool expected_value = pinhole.project(R * pinhole.ray(Eigen::Vector2d(u, v)), &p) && p.x() > 0.5 &&
                                  p.y() > 0.5 && p.x() < pinhole.width_px - 1.5 && p.y() < pinhole.height_px - 1.5;
      if (!std::isfinite(f[0])) {
        ++without;
        continue;
      }
      if (!expected_value) continue;  // at the image edge either is right
      ++with_value;
      errors.push_back((Eigen::Vector2d(f[0], f[1]) - (p - Eigen::Vector2d(u, v))).norm());
      worst = std::max(worst, errors.back());
    }
  std::sort(errors.begin(), errors.end());
  INFO("worst flow error " << worst << " px, median " << errors[errors.size() / 2]);
  CHECK(with_value > 0.8 * pinhole.width_px * pinhole.height_px);
  CHECK(without > 0);  // the band, and what leaves the image
  CHECK(errors[errors.size() / 2] < 0.002);  // bilinear in the smooth flow
  CHECK(worst < 0.04);                       // nearest beside the band without value
}

TEST_CASE("c3reg undistort: the synthetic sequence and its ground truth as a pinhole sequence", "[undistort]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir dir("undistort_cli");
  const std::string frames = " --set sequence.num_frames=3";
  auto r = c3reg_test::run_c3reg("rendergt " + seq + "/config.yaml --transform " + seq + "/gt.yaml --quiet --out " +
                                 (dir / "gt_omni") + frames);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string out = dir / "pin";
  r = c3reg_test::run_c3reg("undistort " + seq + "/config.yaml --fov 100 --size 161x129 --out " + out + " --gt " +
                            (dir / "gt_omni") + frames);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("wrote " + out + ": 3 frames, 3 depth frames, 3 ground-truth frames"));
  for (const char* name : {"mask.png", "camera.yaml", "config.yaml", "undistort.yaml", "rgb/0002.png", "depth/0002.png",
                           "gt/0000_depth.tiff", "gt/0000_normals.tiff", "gt/0001_flow.tiff", "gt/0002_occlusion.png",
                           "gt/0002_diffuse.png", "gt/pose.txt"}) {
    INFO(name);
    CHECK(fs::exists(out + "/" + name));
  }
  CHECK_FALSE(fs::exists(out + "/gt/0000_flow.tiff"));
  CHECK(cv::imread(out + "/rgb/0001.png", cv::IMREAD_UNCHANGED).size() == cv::Size(161, 129));

  // The new config loads with the pinhole camera and points at the new frames and the original mesh and poses.
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  const c3reg::RunConfig pin = c3reg::resolve_run_config(c3reg::Config::load(out + "/config.yaml", {}), registry);
  const c3reg::RunConfig src = c3reg::resolve_run_config(c3reg::Config::load(seq + "/config.yaml", {}), registry);
  CHECK(pin.camera.name == "pinhole");
  CHECK(pin.camera.params.get_double("fx") == Approx(80.5 / std::tan(50 * kPi / 180)).epsilon(1e-12));
  CHECK(pin.camera.params.get_double("cx") == 80);
  CHECK(fs::exists(pin.sequence.rgb_path(0)));
  CHECK(fs::equivalent(pin.sequence.mesh_path, src.sequence.mesh_path));
  CHECK(fs::equivalent(pin.sequence.pose_log_path, src.sequence.pose_log_path));
  CHECK(pin.depth_estimator.params.get_string("folder") == "depth");
  const YAML::Node record = YAML::LoadFile(out + "/undistort.yaml");
  CHECK(record["fov_deg"].as<double>() == 100);
  CHECK(record["max_round_trip_error_px"].as<double>() < 1e-3);

  // The network depth along the optical axis: the pinhole's centre pixel sees the omni centre's ray.
  auto omni = registry.create<c3reg::CameraModel>(src.camera.name, src.camera.params);
  Eigen::Vector2d centre;
  REQUIRE(omni->project(Eigen::Vector3d(0, 0, 1), &centre));
  const cv::Mat depth_omni = c3reg::read_depth_frame(seq + "/depth/0001.png", omni->width_px(), omni->height_px());
  const cv::Mat depth_pin = c3reg::read_depth_frame(out + "/depth/0001.png", 161, 129);
  const int cu = static_cast<int>(std::floor(centre.x())), cv_ = static_cast<int>(std::floor(centre.y()));
  float lo = 1e9f, hi = 0;
  for (int dv = 0; dv < 2; ++dv)
    for (int du = 0; du < 2; ++du) {
      lo = std::min(lo, depth_omni.at<float>(cv_ + dv, cu + du));
      hi = std::max(hi, depth_omni.at<float>(cv_ + dv, cu + du));
    }
  CHECK(depth_pin.at<float>(64, 80) >= lo - 0.002f);
  CHECK(depth_pin.at<float>(64, 80) <= hi + 0.002f);

  // Ground truth rendered with the pinhole config agrees with the resampled omni ground truth.
  r = c3reg_test::run_c3reg("rendergt " + out + "/config.yaml --transform " + seq + "/gt.yaml --quiet --out " +
                            (dir / "gt_pin"));
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const cv::Mat valid = cv::imread(out + "/mask.png", cv::IMREAD_UNCHANGED);
  for (int f : {0, 2}) {
    const std::string name = c3reg::gt::frame_file_name(f, "depth.tiff");
    const cv::Mat resampled = c3reg::read_depth_frame(out + "/gt/" + name, 161, 129);
    const cv::Mat rendered = c3reg::read_depth_frame(dir / ("gt_pin/" + name), 161, 129);
    std::vector<float> errors;
    for (int v = 0; v < 129; ++v)
      for (int u = 0; u < 161; ++u)
        if (valid.at<uint8_t>(v, u) && rendered.at<float>(v, u) > 0 && resampled.at<float>(v, u) > 0)
          errors.push_back(std::abs(resampled.at<float>(v, u) - rendered.at<float>(v, u)) / rendered.at<float>(v, u));
    REQUIRE(errors.size() > 0.5 * 161 * 129);
    std::sort(errors.begin(), errors.end());
    INFO("frame " << f << ": median relative depth error " << errors[errors.size() / 2] << ", 95th "
                  << errors[errors.size() * 95 / 100]);
    CHECK(errors[errors.size() / 2] < 5e-4);
    CHECK(errors[errors.size() * 95 / 100] < 5e-3);
  }
  {
    const cv::Mat resampled = c3reg::decode_flow_u16(cv::imread(out + "/gt/0001_flow.tiff", cv::IMREAD_UNCHANGED));
    const cv::Mat rendered = c3reg::decode_flow_u16(cv::imread(dir / "gt_pin/0001_flow.tiff", cv::IMREAD_UNCHANGED));
    std::vector<double> errors;
    for (int v = 0; v < 129; ++v)
      for (int u = 0; u < 161; ++u) {
        const cv::Vec2f a = resampled.at<cv::Vec2f>(v, u), b = rendered.at<cv::Vec2f>(v, u);
        if (std::isfinite(a[0]) && std::isfinite(b[0])) errors.push_back(std::hypot(a[0] - b[0], a[1] - b[1]));
      }
    REQUIRE(errors.size() > 0.5 * 161 * 129);
    std::sort(errors.begin(), errors.end());
    INFO("median flow difference " << errors[errors.size() / 2] << " px, 95th " << errors[errors.size() * 95 / 100]);
    CHECK(errors[errors.size() / 2] < 0.01);
    CHECK(errors[errors.size() * 95 / 100] < 0.05);
  }
}

TEST_CASE("c3reg undistort: bad input is refused and nothing is written", "[undistort][bad_input]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir dir("undistort_bad");
  const std::string out = dir / "pin";
  auto r = c3reg_test::run_c3reg("undistort " + seq + "/config.yaml --fov 180 --size 64x48 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("--fov 180: the horizontal field of view must be in (0, 180) degrees"));
  r = c3reg_test::run_c3reg("undistort " + seq + "/config.yaml --fov 90 --size 640 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("--size '640': expected WIDTHxHEIGHT"));
  r = c3reg_test::run_c3reg("undistort " + seq + "/config.yaml --fov 90 --size 64x0 --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("--size '64x0'"));
  CHECK_FALSE(fs::exists(out));

  // A frame of another size than the camera's.
  fs::create_directories(dir / "rgb");
  cv::imwrite(dir / "rgb/0000.png", cv::Mat(80, 100, CV_8UC3, cv::Scalar(9, 9, 9)));
  r = c3reg_test::run_c3reg("undistort " + seq + "/config.yaml --fov 90 --size 64x48 --out " + out +
                            " --set sequence.num_frames=1 --set sequence.rgb_folder=" + (dir / "rgb"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir / "rgb/0000.png") && Contains("100x80") && Contains("338x270"));
  CHECK_FALSE(fs::exists(out));
  CHECK(fs::directory_iterator(dir.path()) != fs::directory_iterator());
  for (const auto& entry : fs::directory_iterator(dir.path())) CHECK(entry.path().filename() == "rgb");

  // An existing output folder is not replaced without --overwrite.
  fs::create_directories(out);
  c3reg_test::write_file(out + "/keep.txt", "x");
  r = c3reg_test::run_c3reg("undistort " + seq + "/config.yaml --fov 90 --size 64x48 --out " + out +
                            " --set sequence.num_frames=1");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(out + ": already exists"));
  CHECK(fs::exists(out + "/keep.txt"));
  // Nor with --overwrite, when c3reg did not write it; a folder it wrote is replaced.
  r = c3reg_test::run_c3reg("undistort " + seq + "/config.yaml --fov 90 --size 64x48 --out " + out +
                            " --set sequence.num_frames=1 --overwrite");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(out + ": is not a folder c3reg wrote"));
  CHECK(fs::exists(out + "/keep.txt"));
  fs::remove_all(out);
  const std::string undistort = "undistort " + seq + "/config.yaml --fov 90 --size 64x48 --out " + out +
                                " --set sequence.num_frames=1";
  REQUIRE(c3reg_test::run_c3reg(undistort).exit_code == 0);
  c3reg_test::write_file(out + "/stale.txt", "x");
  r = c3reg_test::run_c3reg(undistort + " --overwrite");
  CHECK(r.exit_code == 0);
  CHECK_FALSE(fs::exists(out + "/stale.txt"));
  CHECK(fs::exists(out + "/rgb/0000.png"));
}
