// Interface of a registration loss. A loss is a cost: lower is better, least at identical inputs. The framework
// averages the per-keyframe cost over the K keyframes (for edge_product this is exactly the paper's eq. 7).
#pragma once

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

class Loss : public Component {
 public:
  static constexpr ComponentKind kKind = ComponentKind::Loss;

  virtual unsigned needs() const = 0;  // FeatureNeeds bits
  // Thread-safe: called concurrently for the candidates of a population.
  virtual double cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const = 0;
};

}  // namespace c3reg
