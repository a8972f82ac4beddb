// The paper's depth-domain baselines (Table 3, "Depth" rows): rendered depth against the target depth itself, no
// edges. A pixel with no hit (0 or less: no surface, or beyond 90 degrees off the axis) reads as no_hit_depth_mm, as
// the edge extraction reads it, so a candidate that misses the mesh is compared, not skipped; depth beyond that is
// clamped to it. Only pixels valid in both keyframes count.
#pragma once

#include <string>

#include "c3reg/loss.h"

namespace c3reg {

class DepthLossBase : public Loss {
 public:
  DepthLossBase(const char* name, double no_hit_depth_mm)
      : no_hit_depth_mm_(no_hit_depth_mm), name_(name), check_what_(std::string(name) + ": depth_mm") {}
  unsigned needs() const override { return kNeedDepth; }
  // Conditions both depths (no hit -> no_hit_depth_mm, all clamped to (0, no_hit_depth_mm]) into per-thread
  // buffers, so the hot loop allocates nothing after the first call, checks them, and compares them.
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const final;

 protected:
  // rendered_mm, target_mm: conditioned CV_32F depths of one size; the masks as in KeyframeFeatures.
  virtual double compare(const cv::Mat& rendered_mm, const cv::Mat& target_mm, const cv::Mat& valid_rendered,
                         const cv::Mat& valid_target) const = 0;
  double no_hit_depth_mm_;

 private:
  const char* name_;
  std::string check_what_;  // for check_pair's messages, made once rather than per call
};

class DepthL1Loss final : public DepthLossBase {
 public:
  static constexpr const char* kDoc =
      "mean |D_rendered - D_target| (mm) over the valid pixels; no hit reads as no_hit_depth_mm";
  explicit DepthL1Loss(double no_hit_depth_mm) : DepthLossBase("depth_l1", no_hit_depth_mm) {}

 protected:
  double compare(const cv::Mat& r, const cv::Mat& t, const cv::Mat& vr, const cv::Mat& vt) const override;
};

class DepthL2Loss final : public DepthLossBase {
 public:
  static constexpr const char* kDoc =
      "mean (D_rendered - D_target)^2 (mm^2) over the valid pixels; no hit reads as no_hit_depth_mm";
  explicit DepthL2Loss(double no_hit_depth_mm) : DepthLossBase("depth_l2", no_hit_depth_mm) {}

 protected:
  double compare(const cv::Mat& r, const cv::Mat& t, const cv::Mat& vr, const cv::Mat& vt) const override;
};

class DepthNccLoss final : public DepthLossBase {
 public:
  static constexpr const char* kDoc =
      "1 - NCC(D_rendered, D_target) over the valid pixels, in [0, 2]; blind to a global scale and offset of the "
      "target depth; 1 when either is constant; no hit reads as no_hit_depth_mm";
  explicit DepthNccLoss(double no_hit_depth_mm) : DepthLossBase("depth_ncc", no_hit_depth_mm) {}

 protected:
  double compare(const cv::Mat& r, const cv::Mat& t, const cv::Mat& vr, const cv::Mat& vt) const override;
};

class DepthGcLoss final : public DepthLossBase {
 public:
  static constexpr const char* kDoc =
      "1 - GC, gradient correlation (Penney et al. 1998; De Silva et al. 2016): GC = (NCC(dD_r/dx, dD_t/dx) + "
      "NCC(dD_r/dy, dD_t/dy)) / 2 with 3x3 Sobel derivatives, over valid pixels whose 3x3 neighbourhood is valid; "
      "in [0, 2]; no hit reads as no_hit_depth_mm";
  explicit DepthGcLoss(double no_hit_depth_mm) : DepthLossBase("depth_gc", no_hit_depth_mm) {}
  // Measured on 24 synthetic runs with GAN-like depth (CT colons and a phantom): every truth within 2.5σ, and
  // the verdict's 3σ under 0.5 deg and 0.5 mm in 23 of them; at 0.2 px, 16 of 24 successes read "check".
  double calibrated_edge_error_px() const override { return 0.1; }

 protected:
  double compare(const cv::Mat& r, const cv::Mat& t, const cv::Mat& vr, const cv::Mat& vt) const override;
};

}  // namespace c3reg
