// Adapter: registers edge_l1, edge_l2 and edge_dice (the edge extraction and blur are set where the features are
// computed; DICE has its binarization threshold).
#include "c3reg/plugin.h"
#include "edge_pixelwise_losses.h"

namespace {

void register_all(c3reg::Registry& r) {
  auto add = [&r](const char* name, const char* doc, std::vector<c3reg::ParamSpec> params, c3reg::ComponentFactory create) {
    c3reg::ComponentInfo info;
    info.kind = c3reg::ComponentKind::Loss;
    info.name = name;
    info.doc = doc;
    info.params = std::move(params);
    info.create = std::move(create);
    r.add(std::move(info));
  };
  add("edge_l1", c3reg::EdgeL1Loss::kDoc, {}, [](const c3reg::Params&) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<c3reg::EdgeL1Loss>();
  });
  add("edge_l2", c3reg::EdgeL2Loss::kDoc, {}, [](const c3reg::Params&) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<c3reg::EdgeL2Loss>();
  });
  add("edge_dice", c3reg::EdgeDiceLoss::kDoc,
      {c3reg::ParamSpec::Double("threshold", 0.5, 0.01, 0.99, "",
                                "blurred edges above this are the edge set (0.5 = half maximum of a straight edge)")},
      [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
        return std::make_unique<c3reg::EdgeDiceLoss>(p.get_double("threshold"));
      });
}

}  // namespace

C3REG_DEFINE_PLUGIN("edge_pixelwise", register_all)
