// One minus the NCC of blurred edges over the valid pixels, in one pass.
#include "edge_ncc_loss.h"

#include "c3reg/loss_util.h"

namespace c3reg {

double EdgeNccLoss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  loss_util::check_pair(rendered.blurred_edges, target.blurred_edges, rendered.valid, target.valid,
                        "edge_ncc: blurred_edges");
  return 1.0 - loss_util::ncc(loss_util::accumulate_valid<loss_util::PairMoments>(
                   rendered.blurred_edges, target.blurred_edges, rendered.valid, target.valid));
}

}  // namespace c3reg
