// The loss the C3VD paper proposes (eqs. 6-7): one minus the mean product of rendered and target blurred edges.
#pragma once

#include "c3reg/loss.h"

namespace c3reg {

class EdgeProductLoss : public Loss {
 public:
  static constexpr const char* kDoc =
      "1 - (1/N) sum_valid E_rendered(u,v) * E_target(u,v), E = blurred edges in [0, 1], N = number of valid "
      "pixels (the paper's eqs. 6-7, which divide by H*W: a constant factor per camera); 1 when nothing is valid. "
      "In [0, 1]; among shifts of one edge map it is least at no shift, but denser rendered edges also lower it.";

  unsigned needs() const override { return kNeedBlurredEdges; }
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;
  // Measured on 24 synthetic runs with GAN-like depth, checked on 6 more (docs/results.md).
  double calibrated_edge_error_px() const override { return 0.2; }
};

}  // namespace c3reg
