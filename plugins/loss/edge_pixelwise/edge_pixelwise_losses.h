// The paper's edge-domain baselines besides NCC (Table 3, "Edges" rows): pixelwise L1 and L2 of the blurred edges,
// and DICE of binarized edges. Only pixels valid in both keyframes count.
#pragma once

#include "c3reg/loss.h"

namespace c3reg {

class EdgeL1Loss final : public Loss {
 public:
  static constexpr const char* kDoc =
      "mean |E_rendered - E_target| over the valid pixels, E = blurred edges in [0, 1]; 0 when nothing is valid";
  unsigned needs() const override { return kNeedBlurredEdges; }
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;
};

class EdgeL2Loss final : public Loss {
 public:
  static constexpr const char* kDoc =
      "mean (E_rendered - E_target)^2 over the valid pixels, E = blurred edges in [0, 1]; 0 when nothing is valid";
  unsigned needs() const override { return kNeedBlurredEdges; }
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;
};

// The paper binarizes the edges for DICE; the binary Canny contours themselves are one pixel wide, so any
// misalignment of a pixel leaves no overlap and the cost is flat almost everywhere. We binarize the blurred edges
// at `threshold` instead (0.5: the half maximum of a straight edge's profile, a band about 2.35 sigma wide).
class EdgeDiceLoss final : public Loss {
 public:
  static constexpr const char* kDoc =
      "1 - DICE = 1 - 2|A and B| / (|A| + |B|), A and B the valid pixels where the blurred edges exceed threshold; "
      "0 when neither has an edge, 1 when only one has";
  explicit EdgeDiceLoss(double threshold) : threshold_(static_cast<float>(threshold)) {}
  unsigned needs() const override { return kNeedBlurredEdges; }
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;

 private:
  float threshold_;
};

}  // namespace c3reg
