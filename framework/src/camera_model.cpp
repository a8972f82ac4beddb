// ScaledCamera: a camera model seen through a resampled image, for coarse-to-fine registration.
#include "c3reg/camera_model.h"

#include <cmath>
#include <string>

#include "c3reg/error.h"

namespace c3reg {

ScaledCamera::ScaledCamera(std::shared_ptr<const CameraModel> full, double scale)
    : full_(std::move(full)), scale_(scale) {
  if (!full_) throw Error("scaled camera: no camera to scale");
  if (!(scale > 0 && std::isfinite(scale)))
    throw Error("scaled camera: scale = " + std::to_string(scale) + ": must be > 0");
  width_ = static_cast<int>(std::lround(full_->width_px() * scale));
  height_ = static_cast<int>(std::lround(full_->height_px() * scale));
  if (width_ < 1 || height_ < 1)
    throw Error("scaled camera: scale " + std::to_string(scale) + " leaves no pixel of the " +
                std::to_string(full_->width_px()) + "x" + std::to_string(full_->height_px()) + " image");
}

// Pixel centres: scaled pixel p covers full-image pixels [(p - 0.5) / s, (p + 0.5) / s], so their centres match.
bool ScaledCamera::unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_camera) const {
  const Eigen::Vector2d full_pixel = (pixel.array() + 0.5) / scale_ - 0.5;
  return full_->unproject(full_pixel, ray_camera);
}

bool ScaledCamera::project(const Eigen::Vector3d& point_camera, Eigen::Vector2d* pixel) const {
  Eigen::Vector2d full_pixel;
  if (!full_->project(point_camera, &full_pixel)) return false;
  *pixel = (full_pixel.array() + 0.5) * scale_ - 0.5;
  return true;
}

}  // namespace c3reg
