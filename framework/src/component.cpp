// Names of the component kinds, as they appear in configs and in `c3reg plugins`.
#include "c3reg/component.h"

namespace c3reg {

namespace {
struct KindName {
  ComponentKind kind;
  const char* name;
};
constexpr KindName kKindNames[] = {{ComponentKind::Camera, "camera"},
                                   {ComponentKind::Renderer, "renderer"},
                                   {ComponentKind::DepthEstimator, "depth_estimator"},
                                   {ComponentKind::Loss, "loss"},
                                   {ComponentKind::Optimizer, "optimizer"}};
}  // namespace

const char* kind_name(ComponentKind kind) {
  for (const auto& k : kKindNames)
    if (k.kind == kind) return k.name;
  return "?";
}

bool kind_from_name(const std::string& name, ComponentKind* kind) {
  for (const auto& k : kKindNames)
    if (name == k.name) {
      *kind = k.kind;
      return true;
    }
  return false;
}

}  // namespace c3reg
