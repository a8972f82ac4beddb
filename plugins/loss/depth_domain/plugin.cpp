// Adapter: registers the four depth-domain losses (depth_l1, depth_l2, depth_ncc, depth_gc), each with the depth a
// pixel without a hit reads as.
#include "c3reg/plugin.h"
#include "depth_losses.h"

namespace {

template <class L>
void add_loss(c3reg::Registry& r, const char* name) {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Loss;
  info.name = name;
  info.doc = L::kDoc;
  info.params = {c3reg::ParamSpec::Double("no_hit_depth_mm", 100, 1, 10000, "mm",
                                          "depth a pixel without a hit reads as, and the clamp of all depth "
                                          "(C3VD's depth frames end at 100 mm)")};
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<L>(p.get_double("no_hit_depth_mm"));
  };
  r.add(std::move(info));
}

void register_all(c3reg::Registry& r) {
  add_loss<c3reg::DepthL1Loss>(r, "depth_l1");
  add_loss<c3reg::DepthL2Loss>(r, "depth_l2");
  add_loss<c3reg::DepthNccLoss>(r, "depth_ncc");
  add_loss<c3reg::DepthGcLoss>(r, "depth_gc");
}

}  // namespace

C3REG_DEFINE_PLUGIN("depth_domain", register_all)
