// Scaramuzza's omnidirectional camera model, as the C3VD paper (eqs. 3-4) and its renderer use it: a pixel's ray
// is (u', v', f(rho)) with [u', v'] = A^-1 ([u, v] - c) and f(rho) = a0 + a2 rho^2 + a3 rho^3 + a4 rho^4.
#pragma once

#include <Eigen/Core>
#include <array>

#include "c3reg/camera_model.h"

namespace c3reg {

// How the three stretch numbers c, d, e fill the 2x2 matrix A.
enum class StretchConvention {
  Paper,           // A = [[c, d], [e, 1]]: the paper's [[e, f], [g, 1]] and the authors' Python data loader
  CudaTransposed,  // A = [[c, e], [d, 1]]: the authors' CUDA renderer (glm::mat2(c, d, e, 1) is column-major)
};

class OmniCamera final : public CameraModel {
 public:
  // Pixels are 0-based with integer values at pixel centres; a0 > 0 makes the optical axis look along +z.
  // Throws Error when the intrinsics cannot describe a camera (non-positive size, a0 <= 0, singular A, NaN).
  OmniCamera(int width_px, int height_px, double cx_px, double cy_px, double a0, double a2, double a3, double a4,
             double c, double d, double e, StretchConvention convention = StretchConvention::Paper);

  int width_px() const override { return width_; }
  int height_px() const override { return height_; }
  // False only outside the model's domain, rho > rho_max() (never inside the image for a sane calibration).
  bool unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_camera) const override;
  // Solves f(rho) / rho = z / r for the one rho in (0, rho_max()]; false when the point lies beyond that, i.e.
  // outside the field of view (which may exceed 180 degrees: points with z < 0 project when the polynomial says so).
  bool project(const Eigen::Vector3d& point_camera, Eigen::Vector2d* pixel) const override;

  // Largest distorted radius rho (px) of the model's domain: where the angle from the axis stops growing with rho
  // (the model would fold over), or a margin beyond the farthest image corner, whichever comes first.
  double rho_max() const { return rho_max_; }
  // Angle (rad) between the optical axis and the ray at rho_max(): half the field of view of the domain.
  double max_angle_from_axis_rad() const { return theta_max_; }
  const Eigen::Matrix2d& stretch() const { return A_; }

 private:
  double f(double rho) const { return a0_ + rho * rho * (a2_ + rho * (a3_ + rho * a4_)); }
  // The rho in [0, rho_max] whose ray has radial part r and axial part z, from a first guess.
  double solve_rho(double r, double z, double rho_guess) const;

  int width_, height_;
  Eigen::Vector2d centre_px_;
  double a0_, a2_, a3_, a4_;
  Eigen::Matrix2d A_, A_inv_;
  double rho_max_ = 0, f_rho_max_ = 0, theta_max_ = 0;

  // rho sampled uniformly in s = tan(theta / 2) on [0, s_max]: smooth and near-linear in s (rho ~ 2 a0 s near the
  // axis), so linear interpolation gives Newton a start that converges in two or three steps.
  static constexpr int kTableSize = 256;
  std::array<double, kTableSize> rho_of_s_{};
  double s_max_ = 0;
};

}  // namespace c3reg
