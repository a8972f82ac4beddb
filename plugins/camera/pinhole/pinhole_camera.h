// The ideal pinhole camera: a reference model with closed-form answers, for tests and for perspective datasets.
#pragma once

#include "c3reg/camera_model.h"

namespace c3reg {

class PinholeCamera final : public CameraModel {
 public:
  // Focal lengths and the principal point in px (0-based, integer values at pixel centres).
  // Throws Error for a non-positive size or focal length, or a non-finite value.
  PinholeCamera(int width_px, int height_px, double fx_px, double fy_px, double cx_px, double cy_px);

  int width_px() const override { return width_; }
  int height_px() const override { return height_; }
  bool unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_camera) const override;
  // False for points on or behind the plane z = 0 of the camera centre.
  bool project(const Eigen::Vector3d& point_camera, Eigen::Vector2d* pixel) const override;

 private:
  int width_, height_;
  double fx_, fy_, cx_, cy_;
};

}  // namespace c3reg
