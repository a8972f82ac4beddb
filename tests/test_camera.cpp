// Camera models: the omnidirectional (Scaramuzza) model of C3VD's Olympus colonoscope, the pinhole reference, the
// coarse-to-fine ScaledCamera and the per-pixel ray table built from a camera.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <memory>
#include <random>

#include "c3reg/camera_model.h"
#include "c3reg/error.h"
#include "c3reg/ray_table.h"
#include "olympus_cf_hq190l.h"
#include "omni_camera.h"
#include "pinhole_camera.h"

using c3reg::OmniCamera;
using c3reg::PinholeCamera;
using c3reg::StretchConvention;
using Catch::Matchers::Contains;

namespace {

namespace oly = c3reg::olympus_cf_hq190l;
const double kPi = 3.14159265358979323846;
double deg(double rad) { return rad * 180 / kPi; }

OmniCamera olympus(StretchConvention convention = StretchConvention::Paper) {
  return OmniCamera(oly::kWidthPx, oly::kHeightPx, oly::kCxPx, oly::kCyPx, oly::kA0, oly::kA2, oly::kA3, oly::kA4,
                    oly::kC, oly::kD, oly::kE, convention);
}

// Angle (deg) between the optical axis and pixel p's ray.
double angle_from_axis_deg(const c3reg::CameraModel& camera, double u, double v) {
  Eigen::Vector3d ray;
  REQUIRE(camera.unproject(Eigen::Vector2d(u, v), &ray));
  return deg(std::acos(ray.z()));
}

}  // namespace

TEST_CASE("omni camera: unproject then project returns every pixel of the Olympus image", "[camera]") {
  const OmniCamera camera = olympus();
  std::vector<Eigen::Vector2d> pixels;
  for (int v = 0; v < camera.height_px(); ++v)
    for (int u = 0; u < camera.width_px(); ++u) pixels.emplace_back(u, v);
  // The outer edges of the corner pixels and sub-pixel points in between.
  const double w = camera.width_px(), h = camera.height_px();
  for (double u : {-0.5, w - 0.5})
    for (double v : {-0.5, h - 0.5}) pixels.emplace_back(u, v);
  for (int k = 0; k < 1000; ++k) pixels.emplace_back(-0.5 + (w * k) / 999.0, 0.37 * k - 0.5);

  // Counted rather than asserted per pixel: a million Catch assertions would take longer than the model.
  std::size_t failed = 0;
  double max_error_px = 0;
  Eigen::Vector2d worst(0, 0);
  for (const Eigen::Vector2d& pixel : pixels) {
    Eigen::Vector3d ray;
    Eigen::Vector2d back;
    if (!camera.unproject(pixel, &ray) || std::abs(ray.norm() - 1) > 1e-12 || !camera.project(ray, &back)) {
      ++failed;
      worst = pixel;
      continue;
    }
    if ((back - pixel).norm() > max_error_px) {
      max_error_px = (back - pixel).norm();
      worst = pixel;
    }
  }
  INFO("worst pixel (" << worst.x() << ", " << worst.y() << ")");
  CHECK(failed == 0);
  CHECK(max_error_px < 1e-6);
  // A point anywhere on the ray, not only at unit distance, lands on the same pixel.
  Eigen::Vector3d ray;
  Eigen::Vector2d back;
  REQUIRE(camera.unproject(Eigen::Vector2d(3, 1070), &ray));
  REQUIRE(camera.project(ray * 87.5, &back));
  CHECK((back - Eigen::Vector2d(3, 1070)).norm() < 1e-6);
}

TEST_CASE("omni camera: project then unproject returns random directions in the field of view", "[camera]") {
  const OmniCamera camera = olympus();
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  int in_image = 0, behind_in_image = 0, refused = 0;
  double max_angle_error_rad = 0;
  for (int k = 0; k < 200000; ++k) {
    const Eigen::Vector3d direction = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    Eigen::Vector2d pixel;
    if (!camera.project(direction, &pixel)) {
      ++refused;
      // Refused only beyond the domain's edge angle.
      REQUIRE(std::acos(direction.z()) > camera.max_angle_from_axis_rad() - 1e-9);
      continue;
    }
    Eigen::Vector3d ray;
    REQUIRE(camera.unproject(pixel, &ray));
    // atan2 of sine and cosine: acos near 1 would add its own ~1e-8 rad of rounding.
    max_angle_error_rad = std::max(max_angle_error_rad, std::atan2(ray.cross(direction).norm(), ray.dot(direction)));
    if (pixel.x() >= -0.5 && pixel.x() <= camera.width_px() - 0.5 && pixel.y() >= -0.5 &&
        pixel.y() <= camera.height_px() - 0.5) {
      ++in_image;
      if (direction.z() < 0) ++behind_in_image;
    }
  }
  // 1e-6 px at ~ 770 px/rad near the axis is ~ 1e-9 rad.
  CHECK(max_angle_error_rad < 1e-9);
  CHECK(in_image > 20000);
  CHECK(refused > 20000);
  // The image corners see beyond 90 degrees, so some directions behind the camera plane are imaged.
  CHECK(behind_in_image > 0);
}

TEST_CASE("omni camera: a pixel's ray is the paper's equations 3-4 worked by hand", "[camera]") {
  const OmniCamera camera = olympus();
  const double du = 100 - oly::kCxPx, dv = 900 - oly::kCyPx;
  // [u', v'] = A^-1 [du, dv] with A = [[c, d], [e, 1]], inverted by the 2x2 adjugate.
  const double det = oly::kC - oly::kD * oly::kE;
  const double u1 = (du - oly::kD * dv) / det, v1 = (-oly::kE * du + oly::kC * dv) / det;
  const double rho = std::sqrt(u1 * u1 + v1 * v1);
  const double f = oly::kA0 + oly::kA2 * rho * rho + oly::kA3 * rho * rho * rho + oly::kA4 * rho * rho * rho * rho;
  Eigen::Vector3d ray;
  REQUIRE(camera.unproject(Eigen::Vector2d(100, 900), &ray));
  CHECK((ray - Eigen::Vector3d(u1, v1, f).normalized()).norm() < 1e-14);
}

TEST_CASE("omni camera: the optical centre looks along +z", "[camera]") {
  const OmniCamera camera = olympus();
  const Eigen::Vector2d centre(oly::kCxPx, oly::kCyPx);
  Eigen::Vector3d ray;
  REQUIRE(camera.unproject(centre, &ray));
  CHECK((ray - Eigen::Vector3d(0, 0, 1)).norm() < 1e-15);

  Eigen::Vector2d pixel;
  REQUIRE(camera.project(Eigen::Vector3d(0, 0, 42), &pixel));
  CHECK((pixel - centre).norm() == 0);
  // Next to the axis the model is a pinhole of focal length a0, bent by A.
  REQUIRE(camera.project(Eigen::Vector3d(1e-9, 0, 1), &pixel));
  CHECK((pixel - centre - camera.stretch() * Eigen::Vector2d(oly::kA0 * 1e-9, 0)).norm() < 1e-12);
  // The -z axis and the origin have no image.
  CHECK_FALSE(camera.project(Eigen::Vector3d(0, 0, -1), &pixel));
  CHECK_FALSE(camera.project(Eigen::Vector3d(0, 0, 0), &pixel));
  CHECK_FALSE(camera.project(Eigen::Vector3d(NAN, 0, 1), &pixel));
}

TEST_CASE("omni camera: field of view of the Olympus model", "[camera]") {
  const OmniCamera camera = olympus();
  const double w = camera.width_px() - 1, h = camera.height_px() - 1;
  const double cx = oly::kCxPx, cy = oly::kCyPx;
  const double horizontal = angle_from_axis_deg(camera, 0, cy) + angle_from_axis_deg(camera, w, cy);
  const double vertical = angle_from_axis_deg(camera, cx, 0) + angle_from_axis_deg(camera, cx, h);
  const double diagonal = angle_from_axis_deg(camera, 0, 0) + angle_from_axis_deg(camera, w, h);
  double widest = 0;  // the largest angle from the axis anywhere in the image: at a corner
  for (int u = 0; u <= w; ++u)
    for (double v : {0.0, h}) widest = std::max(widest, angle_from_axis_deg(camera, u, v));
  for (int v = 0; v <= h; ++v)
    for (double u : {0.0, w}) widest = std::max(widest, angle_from_axis_deg(camera, u, v));
  // The paper's "~170 degrees": the radius (px from the centre) at which the view cone is 170 degrees wide.
  Eigen::Vector2d at_85deg;
  REQUIRE(camera.project(Eigen::Vector3d(std::sin(85 * kPi / 180), 0, std::cos(85 * kPi / 180)), &at_85deg));
  const double radius_170deg_px = (at_85deg - Eigen::Vector2d(cx, cy)).norm();
  std::printf("Olympus CF-HQ190L field of view: horizontal %.2f, vertical %.2f, diagonal %.2f deg; widest ray %.2f deg "
              "from the axis; a 170 deg cone images at %.1f px from the centre; domain edge %.2f deg at rho %.1f\n",
              horizontal, vertical, diagonal, widest, radius_170deg_px, deg(camera.max_angle_from_axis_rad()),
              camera.rho_max());

  // From atan(rho / f(rho)) at the borders, rho ~ distance from (cx, cy): left 678.5 px (f ~ 337, 63.6 deg) +
  // right 670.5 px (62.4 deg); top 543 px (f ~ 526, 45.9 deg) + bottom 536 px (45.2 deg); corner (0, 0) 869 px
  // (f ~ -116: 97.6 deg, behind the camera plane) + corner (W-1, H-1) 858 px (95.6 deg).
  CHECK(horizontal == Approx(126.0).margin(1.0));
  CHECK(vertical == Approx(91.1).margin(1.0));
  CHECK(diagonal == Approx(193.2).margin(1.0));
  CHECK(widest == Approx(97.6).margin(0.3));
  // So a 170 deg view lies between the image's edges and its corners: the image circle of the scope's mask.
  CHECK(radius_170deg_px > 0.5 * camera.width_px());
  CHECK(radius_170deg_px < std::hypot(0.5 * camera.width_px(), 0.5 * camera.height_px()));
}

TEST_CASE("omni camera: beyond the domain's edge a point has no pixel", "[camera]") {
  const OmniCamera camera = olympus();
  const double edge = camera.max_angle_from_axis_rad();
  Eigen::Vector2d pixel;
  CHECK(camera.project(Eigen::Vector3d(std::sin(edge - 1e-3), 0, std::cos(edge - 1e-3)), &pixel));
  CHECK_FALSE(camera.project(Eigen::Vector3d(std::sin(edge + 1e-3), 0, std::cos(edge + 1e-3)), &pixel));
  // The domain holds the whole image with a margin, so the image corners are well inside it.
  CHECK(camera.rho_max() > 1.1 * std::hypot(oly::kCxPx, oly::kCyPx));
  Eigen::Vector3d ray;
  CHECK_FALSE(camera.unproject(Eigen::Vector2d(oly::kCxPx + 1.01 * camera.rho_max(), oly::kCyPx), &ray));

  // A lens whose model folds over inside the image: f = 500 + 1e-3 rho^2 has d/drho (f / rho) = 0 at
  // rho = sqrt(500 / 1e-3) = 707.1 px; beyond it a ray would be imaged twice, so it has none.
  const OmniCamera folding(1350, 1080, 675, 540, 500, 1e-3, 0, 0, 1, 0, 0);
  CHECK(folding.rho_max() == Approx(std::sqrt(5e5)).epsilon(1e-9));
  CHECK(folding.unproject(Eigen::Vector2d(675 + 700, 540), &ray));
  Eigen::Vector2d back;
  REQUIRE(folding.project(ray, &back));
  CHECK((back - Eigen::Vector2d(675 + 700, 540)).norm() < 1e-6);
  CHECK_FALSE(folding.unproject(Eigen::Vector2d(675 + 710, 540), &ray));
  CHECK_FALSE(folding.unproject(Eigen::Vector2d(0, 0), &ray));
}

TEST_CASE("omni camera: the stretch matrix read as the CUDA renderer does moves the periphery, not the centre",
          "[camera]") {
  const OmniCamera paper = olympus(StretchConvention::Paper);
  const OmniCamera cuda = olympus(StretchConvention::CudaTransposed);
  CHECK(paper.stretch()(0, 1) == oly::kD);
  CHECK(cuda.stretch()(0, 1) == oly::kE);
  Eigen::Vector2d p, q;
  REQUIRE(paper.project(Eigen::Vector3d(0, 0, 1), &p));
  REQUIRE(cuda.project(Eigen::Vector3d(0, 0, 1), &q));
  CHECK((p - q).norm() == 0);
  // Same ray, two pixels: A - A^T = (d - e) [[0, 1], [-1, 0]] moves a point at radius rho by |d - e| rho ~ 5.8e-3 rho.
  const double w = paper.width_px() - 1, h = paper.height_px() - 1;
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0), Eigen::Vector2d(0, h),
                                        Eigen::Vector2d(w, h)}) {
    Eigen::Vector3d ray;
    REQUIRE(paper.unproject(corner, &ray));
    REQUIRE(cuda.project(ray, &q));
    const double shift_px = (q - corner).norm();
    std::printf("cuda_transposed moves corner (%.0f, %.0f) by %.2f px\n", corner.x(), corner.y(), shift_px);
    CHECK(shift_px > 1.0);
    CHECK(shift_px < 6.0);
  }
}

TEST_CASE("omni camera: intrinsics that describe no camera are refused", "[camera]") {
  using oly::kA0;
  using oly::kCxPx;
  using oly::kCyPx;
  auto make = [](int w, double a0, double c, double d, double e) {
    return OmniCamera(w, 1080, kCxPx, kCyPx, a0, oly::kA2, oly::kA3, oly::kA4, c, d, e);
  };
  CHECK_NOTHROW(make(1350, kA0, 1, 0, 0));
  CHECK_THROWS_AS(make(1350, 0.0, 1, 0, 0), c3reg::Error);
  CHECK_THROWS_WITH(make(1350, -769, 1, 0, 0), Contains("a0 = -769") && Contains("> 0"));
  CHECK_THROWS_WITH(make(1350, kA0, 0.5, 1, 0.5), Contains("singular"));  // det = c - d e = 0
  CHECK_THROWS_WITH(make(0, kA0, 1, 0, 0), Contains("0x1080"));
  CHECK_THROWS_WITH(make(1350, kA0, NAN, 0, 0), Contains("finite"));
  // f / rho must fall with rho for the angle to grow; a2 = +1 makes it rise from rho = sqrt(a0) ~ 0.04 px.
  CHECK_THROWS_WITH(OmniCamera(1350, 1080, kCxPx, kCyPx, 0.001, 1, 0, 0, 1, 0, 0), Contains("stops growing"));
}

TEST_CASE("pinhole camera: closed-form projection and rays", "[camera]") {
  const PinholeCamera camera(640, 480, 500, 400, 320, 240);
  Eigen::Vector2d pixel;
  REQUIRE(camera.project(Eigen::Vector3d(1, 2, 4), &pixel));
  CHECK(pixel.x() == Approx(500.0 * 1 / 4 + 320));
  CHECK(pixel.y() == Approx(400.0 * 2 / 4 + 240));
  Eigen::Vector3d ray;
  REQUIRE(camera.unproject(Eigen::Vector2d(445, 440), &ray));
  CHECK((ray - Eigen::Vector3d(1, 2, 4).normalized()).norm() < 1e-15);
  REQUIRE(camera.unproject(Eigen::Vector2d(320, 240), &ray));
  CHECK((ray - Eigen::Vector3d(0, 0, 1)).norm() == 0);
  CHECK_FALSE(camera.project(Eigen::Vector3d(1, 1, 0), &pixel));
  CHECK_FALSE(camera.project(Eigen::Vector3d(1, 1, -3), &pixel));
  CHECK_THROWS_WITH(PinholeCamera(640, 480, 0, 400, 320, 240), Contains("focal"));
  CHECK_THROWS_AS(PinholeCamera(640, -1, 500, 400, 320, 240), c3reg::Error);
}

TEST_CASE("scaled camera: pixel p of the half-size image sees what full-image pixel 2p + 0.5 sees", "[camera]") {
  auto full = std::make_shared<OmniCamera>(olympus());
  const c3reg::ScaledCamera half(full, 0.5);
  CHECK(half.width_px() == 675);
  CHECK(half.height_px() == 540);
  CHECK(c3reg::ScaledCamera(full, 0.25).width_px() == 338);  // lround(337.5)
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0, 0), Eigen::Vector2d(10.25, 500), Eigen::Vector2d(674, 539)}) {
    Eigen::Vector3d ray_half, ray_full;
    REQUIRE(half.unproject(p, &ray_half));
    REQUIRE(full->unproject(2 * p.array() + 0.5, &ray_full));
    CHECK((ray_half - ray_full).norm() < 1e-15);
    Eigen::Vector2d back;
    REQUIRE(half.project(ray_half, &back));
    CHECK((back - p).norm() < 1e-6);
  }
  CHECK_THROWS_AS(c3reg::ScaledCamera(full, 0.0), c3reg::Error);
  CHECK_THROWS_AS(c3reg::ScaledCamera(nullptr, 0.5), c3reg::Error);
}

TEST_CASE("ray table: one unit ray per pixel, active inside the mask", "[camera]") {
  const PinholeCamera camera(8, 6, 4, 4, 3.5, 2.5);
  cv::Mat mask(6, 8, CV_8U, cv::Scalar(255));
  mask.at<uint8_t>(1, 2) = 0;  // row 1, column 2
  mask.at<uint8_t>(5, 7) = 0;
  const c3reg::RayTable table = c3reg::make_ray_table(camera, mask);
  REQUIRE(table.width_px == 8);
  REQUIRE(table.height_px == 6);
  REQUIRE(table.ray_camera.size() == 48);
  int active = 0;
  for (int v = 0; v < 6; ++v) {
    for (int u = 0; u < 8; ++u) {
      if (!table.active[table.index(u, v)]) continue;
      ++active;
      Eigen::Vector3d ray;
      REQUIRE(camera.unproject(Eigen::Vector2d(u, v), &ray));
      CHECK((table.ray_camera[table.index(u, v)].cast<double>() - ray).norm() < 1e-6);
    }
  }
  CHECK(active == 46);
  CHECK(table.active[table.index(2, 1)] == 0);
  CHECK(table.active[table.index(7, 5)] == 0);

  const c3reg::RayTable all = c3reg::make_ray_table(camera, cv::Mat());
  CHECK(std::count(all.active.begin(), all.active.end(), 1) == 48);
  CHECK_THROWS_WITH(c3reg::make_ray_table(camera, cv::Mat(6, 7, CV_8U)), Contains("7x6") && Contains("8x6"));
  CHECK_THROWS_WITH(c3reg::make_ray_table(camera, cv::Mat(6, 8, CV_32F)), Contains("CV_8U"));
}

TEST_CASE("omni camera: projection is fast enough to run per pixel", "[camera][speed]") {
  const OmniCamera camera = olympus();
  std::vector<Eigen::Vector3d> rays;
  for (int v = 0; v < camera.height_px(); v += 4)
    for (int u = 0; u < camera.width_px(); u += 4) {
      rays.emplace_back();
      REQUIRE(camera.unproject(Eigen::Vector2d(u, v), &rays.back()));
    }
  // CPU time of this thread, not wall time: the machine may be shared.
  const std::clock_t start = std::clock();
  double checksum = 0;
  Eigen::Vector2d pixel;
  for (int repeat = 0; repeat < 4; ++repeat)
    for (const Eigen::Vector3d& ray : rays) {
      camera.project(ray, &pixel);
      checksum += pixel.x();
    }
  const double ns_per_call = 1e9 * (std::clock() - start) / CLOCKS_PER_SEC / (4.0 * rays.size());
  std::printf("omni project: %.1f ns per call (%zu calls, checksum %.0f)\n", ns_per_call, 4 * rays.size(), checksum);
  // Generous, so a sanitizer or debug build does not fail it; a regression to a general root finder per call
  // (microseconds) does.
  CHECK(ns_per_call < 2000);
}
