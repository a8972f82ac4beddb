// Edge features of a depth frame (the paper's E(D)): Canny contours of depth discontinuities, binarized, masked to
// the eroded scope and blurred with a normalized Gaussian. Runs once per candidate and keyframe, so it reuses the
// output's buffers and a per-thread scratch: after the first call at a given size it allocates no image memory.
#pragma once

#include <opencv2/core.hpp>

#include "c3reg/loss.h"

namespace c3reg {

struct EdgeSettings {
  // Std of the Gaussian that blurs the binary edges (px); 0 = no blur (blurred_edges is the binary map). Also the
  // config's edges.sigma_px default (setting_binding.h).
  double sigma_px = 3.0;
  // Canny hysteresis thresholds on the gradient magnitude, in units of the per-pixel derivative of the Canny input:
  // log(depth/mm) when log_depth (≈ relative depth change per pixel), else mm per pixel (then choose them anew,
  // e.g. 1 and 2.5). A sharp step from z1 to z2 gives |log(z2/z1)|/2 per pixel (0.35 for 20 -> 40 mm), a wall
  // tilted by θ about tan(θ)/f_px (0.007 at 80° and f = 770 px, 0.03 at quarter scale), so the defaults keep
  // occluding contours of ≥ 20 % depth jumps and reject smooth walls up to very grazing angles.
  double canny_low = 0.04;
  double canny_high = 0.10;
  int aperture = 3;            // Sobel aperture: 3, 5 or 7
  bool l2_gradient = true;     // Euclidean gradient magnitude (isotropic: a circle's edge does not depend on angle)
  double max_depth_mm = 100;   // no hit (0) reads as this far; depth is clamped to it (C3VD clamps at 100 mm)
  int border_erosion_px = 4;   // for make_valid_mask: must exceed the Canny footprint at the mask border (~2 px)
  bool log_depth = true;       // Canny on log depth: a global scale error of predicted depth becomes an offset
  // The colour domain (the paper's baseline): Canny thresholds on the per-pixel derivative of log linear intensity,
  // so that exposure (a global gain) does not matter, as log depth makes depth scale not matter. A sharp step of
  // intensity ratio q reads log(q)/2 per pixel: the high threshold 0.7 wants q > 4, a fold's rim (20 mm) against
  // its far side (50 mm and more, inverse square). The mucosa's vessels are steps of 2-3 too: at 0.1/0.25 they gave
  // most target edges of the synthetic frames, at 0.35/0.7 mostly fold contours remain (judged on overlays of
  // synthetic frames; texture is what this domain fights).
  double intensity_canny_low = 0.35;
  double intensity_canny_high = 0.70;
};

// Depth below this is clamped to it before the log (no real surface is closer to the lens).
constexpr double kEdgeMinDepthMm = 0.01;
constexpr double kEdgeMinIntensity = 1.0 / 255.0;
// Fixed gain from the per-pixel derivative (Sobel normalized to a unit-slope ramp) to the CV_16S counts cv::Canny
// reads. 600 keeps the steepest possible step in range in both modes (half of 100 mm per pixel, or of
// log(100 / 0.01) per pixel, is below 32767 / 600) with a resolution of 0.0017 per pixel.
constexpr double kCannyCountsPerUnit = 600.0;

// Throws Error naming the first bad field (sigma_px < 0, thresholds < 0 or low > high, aperture not 3/5/7,
// max_depth_mm <= kEdgeMinDepthMm, border_erosion_px < 0).
void validate_edge_settings(const EdgeSettings& settings);

// Fills the fields of *out named by `needs` (FeatureNeeds bits): depth_mm (shares depth_mm's data, no copy),
// edges (CV_8U 0/1, zero outside valid), blurred_edges (CV_32F in [0, 1], an isolated straight edge peaks at 1,
// zero outside valid); out->valid always shares `valid`. Fields not needed are left as they were.
// depth_mm: CV_32F, 0 (or negative, NaN) where there is no hit; valid: CV_8U of the same size, non-zero = counts
// (from make_valid_mask). Thread-safe for distinct outputs. cv::Canny may split rows over OpenCV's thread pool;
// when several threads call this at once, OpenCV runs all but one of them serially, and results do not depend on it.
void compute_edge_features(const cv::Mat& depth_mm, const cv::Mat& valid, const EdgeSettings& settings,
                           unsigned needs, KeyframeFeatures* out);

// The same features of a linear grey image (CV_32F, 0..1: a decoded video frame, or a Lambertian render lit from
// the camera), on its log with the intensity thresholds, for registering in the colour domain. Intensity below
// kEdgeMinIntensity (one 8-bit step; black, or no hit) is clamped to it. depth_mm is left as it was.
void compute_intensity_edge_features(const cv::Mat& intensity, const cv::Mat& valid, const EdgeSettings& settings,
                                     unsigned needs, KeyframeFeatures* out);

// The same features of an edge map that is given, not detected (CV_32F; a predicted edge image, C3VDv3's
// `edges/`, binarized at full size and reduced with INTER_AREA): a pixel is an edge where the map is above 0, so a
// one-pixel contour of the full-size image stays a contour at every stage's scale. depth_mm is left as it was.
void compute_edge_map_features(const cv::Mat& edge_map, const cv::Mat& valid, const EdgeSettings& settings,
                               unsigned needs, KeyframeFeatures* out);

// The pixels that count: the scope mask (CV_8U, non-zero inside) eroded by a disc of radius erosion_px, as CV_8U
// 0/1. Outside the image counts as inside, since the image border is no depth discontinuity (Sobel reflects there).
cv::Mat make_valid_mask(const cv::Mat& scope_mask, int erosion_px);

}  // namespace c3reg
