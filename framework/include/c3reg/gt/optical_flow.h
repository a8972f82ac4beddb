// Ground-truth optical flow as C3VD defines it: from the current frame to the previous one. For a pixel p of the
// current frame that sees surface point P, the flow is pixel(P in the previous camera) - p, so sampling the previous
// frame at p + flow gives back the current frame where the flow has a value.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "c3reg/camera_model.h"
#include "c3reg/ray_table.h"

namespace c3reg::gt {

// P is taken as visible in the previous frame when the previous render's z-depth at P's pixel (nearest of the four
// neighbours) is within this of P's own z-depth there. The relative part covers oblique surfaces, whose depth moves
// fast across a pixel; a fold in front of P is millimetres nearer, far outside the tolerance.
struct FlowVisibility {
  double tolerance_mm = 0.1;
  double tolerance_fraction = 0.02;  // of P's z-depth
};

// depth_*_mm: CV_32F z-depth renders of the two frames through `rays` (0 = no hit or inactive pixel).
// T_previous_current: the current camera's pose in the previous camera's frame (T_model_prev⁻¹ · T_model_cur).
// Returns CV_32FC2 (dx, dy) in px; NaN where there is no value: no surface at p, P behind or outside the previous
// camera's image, on an inactive (masked) pixel there, or hidden there by other surface.
cv::Mat optical_flow_to_previous(const CameraModel& camera, const RayTable& rays, const cv::Mat& depth_current_mm,
                                 const Eigen::Isometry3d& T_previous_current, const cv::Mat& depth_previous_mm,
                                 const FlowVisibility& visibility = {});

}  // namespace c3reg::gt
