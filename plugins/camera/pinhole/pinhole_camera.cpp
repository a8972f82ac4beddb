// Pinhole projection u = fx x / z + cx, v = fy y / z + cy, and its inverse ray.
#include "pinhole_camera.h"

#include <cmath>
#include <string>

#include "c3reg/error.h"

namespace c3reg {

PinholeCamera::PinholeCamera(int width_px, int height_px, double fx_px, double fy_px, double cx_px, double cy_px)
    : width_(width_px), height_(height_px), fx_(fx_px), fy_(fy_px), cx_(cx_px), cy_(cy_px) {
  if (width_px <= 0 || height_px <= 0)
    throw Error("pinhole camera: image size " + std::to_string(width_px) + "x" + std::to_string(height_px) +
                " must be positive");
  if (!std::isfinite(cx_px) || !std::isfinite(cy_px)) throw Error("pinhole camera: cx and cy must be finite");
  if (!(fx_px > 0 && fy_px > 0 && std::isfinite(fx_px) && std::isfinite(fy_px)))
    throw Error("pinhole camera: fx = " + std::to_string(fx_px) + ", fy = " + std::to_string(fy_px) +
                ": focal lengths must be finite and > 0");
}

bool PinholeCamera::unproject(const Eigen::Vector2d& pixel, Eigen::Vector3d* ray_camera) const {
  const Eigen::Vector3d ray((pixel.x() - cx_) / fx_, (pixel.y() - cy_) / fy_, 1.0);
  if (!ray.allFinite()) return false;
  *ray_camera = ray.normalized();
  return true;
}

bool PinholeCamera::project(const Eigen::Vector3d& point_camera, Eigen::Vector2d* pixel) const {
  const double z = point_camera.z();
  if (!(z > 0) || !point_camera.allFinite()) return false;
  *pixel = Eigen::Vector2d(fx_ * point_camera.x() / z + cx_, fy_ * point_camera.y() / z + cy_);
  return true;
}

}  // namespace c3reg
