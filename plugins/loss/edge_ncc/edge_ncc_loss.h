// An ablation of the paper's loss: one minus the normalized cross-correlation of the blurred edges.
#pragma once

#include "c3reg/loss.h"

namespace c3reg {

class EdgeNccLoss : public Loss {
 public:
  static constexpr const char* kDoc =
      "1 - NCC(E_rendered, E_target) over the valid pixels, NCC = cov / (std_rendered * std_target), E = blurred "
      "edges; in [0, 2], 0 = identical up to gain and offset. 1 when either image is constant there (e.g. has no "
      "edges): NCC is undefined and counts as uncorrelated.";

  unsigned needs() const override { return kNeedBlurredEdges; }
  double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const override;
};

}  // namespace c3reg
