// A trivial loss used by the loader's test plugins (cost = mean absolute difference of blurred edges).
#pragma once

#include <opencv2/core.hpp>

#include "c3reg/loss.h"

namespace c3reg_test {
class TrivialLoss : public c3reg::Loss {
 public:
  unsigned needs() const override { return c3reg::kNeedBlurredEdges; }
  double cost(const c3reg::KeyframeFeatures& a, const c3reg::KeyframeFeatures& b) const override {
    return cv::norm(a.blurred_edges, b.blurred_edges, cv::NORM_L1) / static_cast<double>(a.blurred_edges.total());
  }
};
inline void register_trivial_loss(c3reg::Registry& r, const char* name) {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Loss;
  info.name = name;
  info.doc = "test loss";
  info.params = {c3reg::ParamSpec::Double("weight", 1.0, 0, 10, "", "a test parameter")};
  info.create = [](const c3reg::Params&) -> std::unique_ptr<c3reg::Component> { return std::make_unique<TrivialLoss>(); };
  r.add(std::move(info));
}
}  // namespace c3reg_test
