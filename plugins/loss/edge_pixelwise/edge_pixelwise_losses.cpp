// Pixelwise edge losses: a single pass over the pixels valid in both keyframes.
#include "edge_pixelwise_losses.h"

#include "c3reg/loss_util.h"

namespace c3reg {

double EdgeL1Loss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  loss_util::check_pair(rendered.blurred_edges, target.blurred_edges, rendered.valid, target.valid,
                        "edge_l1: blurred_edges");
  const auto sum = loss_util::accumulate_valid<loss_util::AbsDiffSum>(rendered.blurred_edges, target.blurred_edges,
                                                                      rendered.valid, target.valid);
  return sum.n > 0 ? sum.s / sum.n : 0.0;
}

double EdgeL2Loss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  loss_util::check_pair(rendered.blurred_edges, target.blurred_edges, rendered.valid, target.valid,
                        "edge_l2: blurred_edges");
  const auto sum = loss_util::accumulate_valid<loss_util::SquareDiffSum>(rendered.blurred_edges,
                                                                         target.blurred_edges, rendered.valid,
                                                                         target.valid);
  return sum.n > 0 ? sum.s / sum.n : 0.0;
}

double EdgeDiceLoss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  loss_util::check_pair(rendered.blurred_edges, target.blurred_edges, rendered.valid, target.valid,
                        "edge_dice: blurred_edges");
  long in_a = 0, in_b = 0, in_both = 0;
  for (int y = 0; y < rendered.blurred_edges.rows; ++y) {
    const float* ea = rendered.blurred_edges.ptr<float>(y);
    const float* eb = target.blurred_edges.ptr<float>(y);
    const uchar* va = rendered.valid.ptr<uchar>(y);
    const uchar* vb = target.valid.ptr<uchar>(y);
    for (int x = 0; x < rendered.blurred_edges.cols; ++x) {
      if (!va[x] || !vb[x]) continue;
      const bool a = ea[x] > threshold_, b = eb[x] > threshold_;
      in_a += a;
      in_b += b;
      in_both += a && b;
    }
  }
  if (in_a + in_b == 0) return 0.0;  // neither has an edge: identical
  return 1.0 - 2.0 * static_cast<double>(in_both) / static_cast<double>(in_a + in_b);
}

}  // namespace c3reg
