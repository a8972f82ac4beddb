// Omnidirectional -> pinhole resampling ("undistortion") of a sequence: C3VD's users often want perspective images.
// The pinhole camera shares the omni camera's centre and axes (x right, y down, z forward), so every pinhole pixel
// sees along one omni ray, and one remap table per sequence turns every image kind into the pinhole camera's.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "c3reg/camera_model.h"
#include "c3reg/run_config.h"

namespace c3reg {

// An ideal pinhole camera in c3reg's pixel convention (0-based, integer values at pixel centres).
struct PinholeIntrinsics {
  int width_px = 0, height_px = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // px

  // fx = fy = (W/2) / tan(fov/2) for a horizontal field of view over the full width, centre ((W-1)/2, (H-1)/2).
  // Error when the field of view is not in (0, 180) degrees or the size is not positive.
  static PinholeIntrinsics from_horizontal_fov(double fov_deg, int width_px, int height_px);
  Eigen::Vector3d ray(const Eigen::Vector2d& pixel) const;  // unit direction, camera frame
  bool project(const Eigen::Vector3d& point_camera, Eigen::Vector2d* pixel) const;  // false for z <= 0
};

// The remap table from the pinhole image to the omni image, built once, and the per-kind resampling. A pinhole
// pixel is valid where the omni camera sees its ray, inside the omni image and inside the source mask (when one is
// given); invalid pixels are 0 (black, no depth, zero normal) or NaN for flow.
class UndistortMap {
 public:
  // source_mask: empty (every pixel) or CV_8U of the omni camera's size, non-zero = image.
  UndistortMap(std::shared_ptr<const CameraModel> omni, const cv::Mat& source_mask, const PinholeIntrinsics& pinhole);

  const PinholeIntrinsics& pinhole() const { return pinhole_; }
  const CameraModel& omni() const { return *omni_; }
  const cv::Mat& source_x() const { return map_x_; }  // CV_32F omni column of each pinhole pixel's ray
  const cv::Mat& source_y() const { return map_y_; }  // CV_32F omni row
  const cv::Mat& valid() const { return valid_; }     // CV_8U 0/255: the pinhole sequence's mask

  // Bilinear (cv::remap), for RGB frames and diffuse renders: any depth and channel count cv::remap takes.
  cv::Mat linear(const cv::Mat& image) const;
  // Nearest source pixel, for normals (CV_32FC3 camera frame, same axes) and any other image: invalid = 0.
  cv::Mat nearest(const cv::Mat& image) const;
  // A 0/255 image (a mask, C3VD's occlusion frames): nearest, AND validity.
  cv::Mat mask(const cv::Mat& mask_u8) const;
  // CV_32F z-depth (mm, 0 = no hit): the same value in both cameras, resampled without mixing across edges.
  cv::Mat depth(const cv::Mat& depth_mm, double edge_fraction = 0.05) const;
  // CV_32FC2 flow to the previous frame (px, NaN = no value) in the omni image -> the same in the pinhole image.
  cv::Mat flow(const cv::Mat& flow_px, double edge_px = 0.5) const;

  // Largest |p - pinhole.project(omni.unproject(table(p)))| over valid pixels (px): the tables' precision.
  double max_round_trip_error_px() const;

 private:
  std::shared_ptr<const CameraModel> omni_;
  PinholeIntrinsics pinhole_;
  cv::Mat map_x_, map_y_, valid_;
  std::vector<int> nearest_;  // per pinhole pixel, the omni pixel's row-major index, -1 where invalid
};

struct UndistortOptions {
  double fov_deg = 0;
  int width_px = 0, height_px = 0;
  std::string out_dir;   // required; refused when it exists unless overwrite
  std::string gt_dir;    // optional: a `c3reg rendergt` folder to resample into out_dir/gt
  bool overwrite = false;
};

struct UndistortReport {
  int frames = 0, depth_frames = 0, gt_frames = 0;
  double seconds = 0, seconds_per_frame = 0, max_round_trip_error_px = 0;
};

// Writes out_dir whole or not at all: rgb/, mask.png, depth/ (the `files` depth estimator's folder, when present),
// gt/ (with gt_dir), camera.yaml (a `pinhole` camera section), config.yaml (the source config on the pinhole
// frames) and undistort.yaml (how it was made). Every frame must have the camera's size (Error naming the file).
UndistortReport run_undistort(const RunConfig& run, const Registry& registry, const UndistortOptions& options,
                              std::ostream& log);

}  // namespace c3reg
