// Adapter: registers the `edge_ncc` loss (NCC of blurred edges; no parameters: the edge extraction and blur are
// set where the features are computed).
#include <cstdio>

#include "c3reg/plugin.h"
#include "edge_ncc_loss.h"

namespace {

void register_all(c3reg::Registry& r) {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Loss;
  info.name = "edge_ncc";
  info.doc = c3reg::EdgeNccLoss::kDoc;
  info.create = [](const c3reg::Params&) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<c3reg::EdgeNccLoss>();
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("edge_ncc", register_all)
