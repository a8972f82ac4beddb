// Interface of a camera intrinsic model. Camera frame: x right, y down, z forward (as C3VD); pixel
// coordinates are 0-based with integer values at pixel centres (as the authors' renderer), u = column, v = row.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "c3reg/component.h"

namespace c3reg {

class CameraModel : public Component {
 public:
  static constexpr ComponentKind kKind = ComponentKind::Camera;

  virtual int width_px() const = 0;
  virtual int height_px() const = 0;

  // Pixel -> unit ray direction in the camera frame. Returns false where the model has no ray.
  virtual bool unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_camera) const = 0;
  // Camera-frame point -> pixel. Returns false where the point has no image (behind a pinhole, outside the
  // omnidirectional model's field of view); the pixel may lie outside the image bounds when true.
  virtual bool project(const Eigen::Vector3d& point_camera, Eigen::Vector2d* pixel) const = 0;
};

// The same camera resampled by `scale` (0.25 = a quarter of the width and height): pixel p of the scaled image
// sees what pixel (p + 0.5) / scale - 0.5 of the full image sees. Used for coarse-to-fine registration.
class ScaledCamera final : public CameraModel {
 public:
  ScaledCamera(std::shared_ptr<const CameraModel> full, double scale);
  int width_px() const override { return width_; }
  int height_px() const override { return height_; }
  bool unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_camera) const override;
  bool project(const Eigen::Vector3d& point_camera, Eigen::Vector2d* pixel) const override;
  double scale() const { return scale_; }

 private:
  std::shared_ptr<const CameraModel> full_;
  double scale_;
  int width_, height_;
};

}  // namespace c3reg
