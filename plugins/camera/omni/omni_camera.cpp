// Scaramuzza's omnidirectional model: closed-form unprojection and a bracketed Newton solve for projection.
#include "omni_camera.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "c3reg/error.h"

namespace c3reg {
namespace {

// The domain reaches this far beyond the farthest image corner, so that a point just outside the frame still has
// a pixel (optical flow that leaves the image); farther out the polynomial is extrapolated far past the checkerboard
// data it was fitted to, and behind-the-camera points would start to project.
constexpr double kDomainMarginOverCorner = 1.2;
// Steps used to find where the model folds over before refining by bisection.
constexpr int kFoldScanSteps = 4096;
constexpr int kMaxNewtonSteps = 60;
// Newton's error after a step of size delta is about |F'' / 2F'| delta^2 (~1e-3 / px * delta^2 for endoscope
// lenses), so once a step is this small (px of rho) the point it lands on is exact to far below 1e-9 px.
constexpr double kLastStepPx = 1e-5;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

OmniCamera::OmniCamera(int width_px, int height_px, double cx_px, double cy_px, double a0, double a2, double a3,
                       double a4, double c, double d, double e, StretchConvention convention)
    : width_(width_px), height_(height_px), centre_px_(cx_px, cy_px), a0_(a0), a2_(a2), a3_(a3), a4_(a4) {
  if (width_px <= 0 || height_px <= 0)
    throw Error("omni camera: image size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                " must be positive");
  for (double v : {cx_px, cy_px, a0, a2, a3, a4, c, d, e})
    if (!std::isfinite(v)) throw Error("omni camera: every intrinsic must be a finite number");
  if (a0 <= 0)
    throw Error("omni camera: a0 = " + num(a0) +
                ": must be > 0 (the ray at the optical centre is (0, 0, a0) and must look along +z)");
  if (convention == StretchConvention::Paper)
    A_ << c, d, e, 1.0;
  else
    A_ << c, e, d, 1.0;
  const double det = A_.determinant();
  if (!(std::abs(det) > 1e-9))
    throw Error("omni camera: stretch matrix A from c = " + num(c) + ", d = " + num(d) + ", e = " + num(e) +
                " is singular (det = " + num(det) + ")");
  A_inv_ = A_.inverse();

  // The domain must hold every pixel of the image, out to the outer edges of the corner pixels.
  double rho_corner = 0;
  for (double u : {-0.5, width_px - 0.5})
    for (double v : {-0.5, height_px - 0.5})
      rho_corner = std::max(rho_corner, (A_inv_ * (Eigen::Vector2d(u, v) - centre_px_)).norm());
  const double rho_limit = kDomainMarginOverCorner * rho_corner;

  // theta(rho) = arccot(f(rho) / rho) grows while d/drho (f / rho) < 0, i.e. while
  // h(rho) = 3 a4 rho^4 + 2 a3 rho^3 + a2 rho^2 - a0 < 0 (h(0) = -a0 < 0). The first sign change is the fold.
  auto h = [&](double rho) { return rho * rho * (a2 + rho * (2 * a3 + rho * 3 * a4)) - a0; };
  rho_max_ = rho_limit;
  for (int i = 1; i <= kFoldScanSteps; ++i) {
    double hi = rho_limit * i / kFoldScanSteps;
    if (h(hi) >= 0) {
      double lo = rho_limit * (i - 1) / kFoldScanSteps;
      for (int k = 0; k < 100 && hi - lo > 1e-12 * rho_limit; ++k) {
        const double mid = 0.5 * (lo + hi);
        (h(mid) < 0 ? lo : hi) = mid;
      }
      rho_max_ = lo;
      break;
    }
  }
  if (rho_max_ < 1)
    throw Error("omni camera: a0 = " + num(a0) + ", a2 = " + num(a2) + ", a3 = " + num(a3) + ", a4 = " + num(a4) +
                ": the angle from the axis stops growing at rho = " + num(rho_max_) + " px, so this is no lens");
  f_rho_max_ = f(rho_max_);
  theta_max_ = std::atan2(rho_max_, f_rho_max_);

  s_max_ = std::tan(0.5 * theta_max_);
  double guess = 0;
  for (int i = 0; i < kTableSize; ++i) {
    const double theta = 2 * std::atan(s_max_ * i / (kTableSize - 1));
    guess = rho_of_s_[i] = solve_rho(std::sin(theta), std::cos(theta), guess);
  }
}

double OmniCamera::solve_rho(double r, double z, double rho_guess) const {
  // F(rho) = r f(rho) - z rho has F(0) = r a0 > 0, F(rho_max) <= 0 (the caller checked), and F / rho decreasing
  // on the domain, so its one root there is bracketed; Newton steps that leave the bracket become bisections.
  double lo = 0, hi = rho_max_;
  double rho = std::min(std::max(rho_guess, lo), hi);
  for (int i = 0; i < kMaxNewtonSteps; ++i) {
    const double F = r * f(rho) - z * rho;
    if (F == 0) break;
    (F > 0 ? lo : hi) = rho;
    const double dF = r * rho * (2 * a2_ + rho * (3 * a3_ + rho * 4 * a4_)) - z;
    const double step = F / dF;
    const double next = rho - step;
    if (next >= lo && next <= hi) {
      if (std::abs(step) <= kLastStepPx) return next;
      rho = next;
    } else {
      rho = 0.5 * (lo + hi);
    }
    if (hi - lo <= 1e-12 * rho_max_) break;
  }
  return rho;
}

bool OmniCamera::unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_camera) const {
  const Eigen::Vector2d distorted = A_inv_ * (pixel - centre_px_);
  const double rho = distorted.norm();
  if (!(rho <= rho_max_)) return false;  // also NaN
  *ray_camera = Eigen::Vector3d(distorted.x(), distorted.y(), f(rho)).normalized();
  return true;
}

bool OmniCamera::project(const Eigen::Vector3d& point_camera, Eigen::Vector2d* pixel) const {
  const double x = point_camera.x(), y = point_camera.y(), z = point_camera.z();
  if (!std::isfinite(x + y + z)) return false;
  const double r = std::sqrt(x * x + y * y);
  if (r == 0) {
    if (!(z > 0)) return false;  // the -z axis and the origin have no pixel
    *pixel = centre_px_;
    return true;
  }
  if (r * f_rho_max_ - z * rho_max_ > 0) return false;  // beyond the domain's edge: outside the field of view

  // s = tan(theta / 2), each form free of cancellation on its side of the image plane.
  const double n = std::sqrt(r * r + z * z);
  const double s = z >= 0 ? r / (n + z) : (n - z) / r;
  const double t = std::min(s / s_max_, 1.0) * (kTableSize - 1);
  const int i = std::min(static_cast<int>(t), kTableSize - 2);
  const double rho_guess = rho_of_s_[i] + (t - i) * (rho_of_s_[i + 1] - rho_of_s_[i]);
  const double rho = solve_rho(r, z, rho_guess);

  *pixel = A_ * Eigen::Vector2d(x * (rho / r), y * (rho / r)) + centre_px_;
  return true;
}

}  // namespace c3reg
