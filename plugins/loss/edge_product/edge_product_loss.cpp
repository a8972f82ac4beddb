// One minus the mean product of blurred edges over the valid pixels.
#include "edge_product_loss.h"

#include "c3reg/loss_util.h"

namespace c3reg {

// We divide by the number of valid pixels, not by H·W as the paper does: pixels outside valid hold no edges in
// either image, so the two differ by the constant factor H·W / N of the camera's scope mask, which moves neither
// the optimum nor any optimizer that is invariant to scaling the cost. The mean over valid pixels is what every
// other loss here takes, and reads the same for cameras whose masks cover different parts of the frame.
double EdgeProductLoss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  loss_util::check_pair(rendered.blurred_edges, target.blurred_edges, rendered.valid, target.valid,
                        "edge_product: blurred_edges");
  const loss_util::ProductSum sum = loss_util::accumulate_valid<loss_util::ProductSum>(
      rendered.blurred_edges, target.blurred_edges, rendered.valid, target.valid);
  if (sum.n == 0) return 1.0;  // no pixel counts: no overlap to reward
  return 1.0 - sum.ab / sum.n;
}

}  // namespace c3reg
