// Intrinsic calibration of Scaramuzza's omnidirectional model (the `omni` camera) from checkerboard corners, as the
// paper's "Camera calibration" did with MATLAB's toolbox: Scaramuzza's linear initialization (2006), then a Ceres
// refinement of the centre, polynomial, stretch and every view's pose. Camera frame x right, y down, z forward;
// pixels 0-based; the board's corners lie at (i·square, j·square, 0) mm in the board frame.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "c3reg/camera_model.h"

namespace c3reg {

// Inner corners cols x rows, in the order findChessboardCorners reports them (row-major, cols per row).
struct BoardGrid {
  int cols = 0, rows = 0;
  double square_mm = 0;
  std::vector<Eigen::Vector3d> points_mm() const;
};

// The `omni` plugin's parameters, stretch A = [[c, d], [e, 1]] (stretch_convention: paper).
struct OmniIntrinsics {
  int width_px = 0, height_px = 0;
  double cx = 0, cy = 0, a0 = 0, a2 = 0, a3 = 0, a4 = 0, c = 1, d = 0, e = 0;
};

// Makes the camera that reprojection errors are measured with (the omni plugin, so that the renderer's model is
// measured); may throw Error for intrinsics that describe no camera.
using OmniCameraFactory = std::function<std::unique_ptr<CameraModel>(const OmniIntrinsics&)>;

struct ReprojectionStats {
  double mean_px = 0, rms_px = 0, max_px = 0;
  int count = 0;        // corners measured
  int unprojected = 0;  // corners whose board point had no pixel (outside the model's field of view)
  bool valid = false;   // false when the intrinsics made no camera
};

struct OmniCalibration {
  OmniIntrinsics initial, refined;
  std::vector<Eigen::Isometry3d> initial_T_cam_board, T_cam_board;  // board-to-camera, per view
  std::vector<ReprojectionStats> initial_view_stats, view_stats;
  ReprojectionStats initial_stats, stats;  // over every corner of every view
  int refine_iterations = 0;
};

// views[i] holds view i's detected corners in BoardGrid order. Throws Error with fewer than 3 views, a view whose
// corner count is not cols·rows, or when the initialization finds no camera.
OmniCalibration calibrate_omni(const std::vector<std::vector<cv::Point2f>>& views, const BoardGrid& board,
                               int width_px, int height_px, const OmniCameraFactory& make_camera);

// Reprojection errors of the corners through `camera` with the given board poses.
ReprojectionStats reprojection_stats(const CameraModel& camera, const std::vector<cv::Point2f>& corners,
                                     const BoardGrid& board, const Eigen::Isometry3d& T_cam_board);

}  // namespace c3reg
