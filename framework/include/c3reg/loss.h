// Interface of a registration loss. A loss is a cost: lower is better, least at identical inputs. The framework
// averages the per-keyframe cost over the K keyframes (for edge_product this is exactly the paper's eq. 7).
#pragma once

#include <memory>

#include <opencv2/core.hpp>

#include "c3reg/component.h"

namespace c3reg {

// What one keyframe's image looks like to a loss. Target features are computed once per keyframe; rendered
// features once per candidate and keyframe. Only the fields named by Loss::needs() are filled.
struct KeyframeFeatures {
  cv::Mat depth_mm;       // CV_32F, 0 where there is no depth
  cv::Mat edges;          // CV_8U, 1 on Canny edges, else 0
  cv::Mat blurred_edges;  // CV_32F in [0, 1], edges blurred with the normalized Gaussian
  cv::Mat valid;          // CV_8U, 1 where the pixel counts (inside the eroded scope mask)
};

enum FeatureNeeds : unsigned {
  kNeedDepth = 1u << 0,
  kNeedEdges = 1u << 1,
  kNeedBlurredEdges = 1u << 2,
};

// What a loss derives once from a keyframe's target features (a distance transform, a filtered target map) and
// reads in every cost() of that keyframe: about 500 calls a generation share one. Opaque to the framework, which
// only keeps it beside the target; a loss casts it back to its own type.
class LossTarget {
 public:
  virtual ~LossTarget() = default;
};

class Loss : public Component {
 public:
  static constexpr ComponentKind kKind = ComponentKind::Loss;

  virtual unsigned needs() const = 0;  // FeatureNeeds bits of the rendered features (and of the target's, by default)
  // FeatureNeeds bits of the target features, if they differ: a loss that prepares the target side may ask more of
  // the target (computed once) and less of every render.
  virtual unsigned target_needs() const { return needs(); }
  // Once per keyframe, before the costs of that keyframe: state derived from the target alone. Default: none.
  virtual std::shared_ptr<const LossTarget> prepare(const KeyframeFeatures& target) const {
    (void)target;
    return nullptr;
  }
  // The cost the framework calls, with what prepare(target) returned. Thread-safe: called concurrently for the
  // candidates of a population. Default: the unprepared cost. A loss that prepares overrides this one and makes
  // the unprepared cost prepare and call it, so that both give the same number (the conformance kit checks that).
  virtual double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target,
                      const LossTarget* prepared) const {
    (void)prepared;
    return cost(rendered, target);
  }
  // The cost without a prepared target (tests, one-off comparisons). Thread-safe.
  virtual double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const = 0;
  // The quality report's resolution term for this loss, in finest-stage px (quality.edge_error_px, when a config
  // leaves it at 0): the systematic edge misplacement at which the reported σ covers the truth on synthetic runs
  // with known truth. Losses differ by several times (docs/results.md, "Calibrating the uncertainty"), so one
  // value for all leaves σ loose for some or tight for others. 0: not calibrated, and the framework's
  // conservative kDefaultEdgeErrorPx applies.
  virtual double calibrated_edge_error_px() const { return 0; }
};

}  // namespace c3reg
