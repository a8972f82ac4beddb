// The paper's depth-domain baselines (Table 3, "Depth" rows): rendered depth against the target depth itself, no
// edges. A pixel with no hit (0 or less: no surface, or beyond 90 degrees off the axis) reads as no_hit_depth_mm, as
// the edge extraction reads it, so a candidate that misses the mesh is compared, not skipped; depth beyond that is
// clamped to it. Only pixels valid in both keyframes count.
#pragma once

#include "c3reg/loss.h"

namespace c3reg {

class DepthLossBase : public Loss {
 public:
  explicit DepthLossBase(double no_hit_depth_mm) : no_hit_depth_mm_(no_hit_depth_mm) {}
  unsigned needs() const override { return kNeedDepth; }

 protected:
  // Depth with no-hit pixels read as no_hit_depth_mm and everything clamped to (0, no_hit_depth_mm]; a per-thread
  // buffer (slot 0 or 1), so the hot loop allocates nothing after the first call.
  const cv::Mat& conditioned(const cv::Mat& depth_mm, int slot, const char* what) const;
  double no_hit_depth_mm_;
};

class DepthL1Loss final : public DepthLossBase {
 public:
  static constexpr const char* kDoc =
      "mean |D_rendered - D_target| (mm) over the valid pixels; no hit reads as no_hit_depth_mm";
  using DepthLossBase::DepthLossBase;
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;
};

class DepthL2Loss final : public DepthLossBase {
 public:
  static constexpr const char* kDoc =
      "mean (D_rendered - D_target)^2 (mm^2) over the valid pixels; no hit reads as no_hit_depth_mm";
  using DepthLossBase::DepthLossBase;
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;
};

class DepthNccLoss final : public DepthLossBase {
 public:
  static constexpr const char* kDoc =
      "1 - NCC(D_rendered, D_target) over the valid pixels, in [0, 2]; blind to a global scale and offset of the "
      "target depth; 1 when either is constant; no hit reads as no_hit_depth_mm";
  using DepthLossBase::DepthLossBase;
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;
};

class DepthGcLoss final : public DepthLossBase {
 public:
  static constexpr const char* kDoc =
      "1 - GC, gradient correlation (Penney et al. 1998; De Silva et al. 2016): GC = (NCC(dD_r/dx, dD_t/dx) + "
      "NCC(dD_r/dy, dD_t/dy)) / 2 with 3x3 Sobel derivatives, over valid pixels whose 3x3 neighbourhood is valid; "
      "in [0, 2]; no hit reads as no_hit_depth_mm";
  using DepthLossBase::DepthLossBase;
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;
};

}  // namespace c3reg
