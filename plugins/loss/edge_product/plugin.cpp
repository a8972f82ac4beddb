// Adapter: registers the `edge_product` loss (the paper's proposed edge-overlap loss; no parameters: the edge
// extraction and blur are set where the features are computed).
#include <cstdio>

#include "c3reg/plugin.h"
#include "edge_product_loss.h"

namespace {

void register_all(c3reg::Registry& r) {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Loss;
  info.name = "edge_product";
  info.doc = c3reg::EdgeProductLoss::kDoc;
  info.create = [](const c3reg::Params&) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<c3reg::EdgeProductLoss>();
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("edge_product", register_all)
