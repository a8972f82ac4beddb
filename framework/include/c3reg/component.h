// What every plugin component shares: its kind. The five interfaces derive from Component.
#pragma once

#include <string>

namespace c3reg {

enum class ComponentKind { Camera, Renderer, DepthEstimator, Loss, Optimizer };

const char* kind_name(ComponentKind kind);  // "camera", "renderer", "depth_estimator", "loss", "optimizer"
bool kind_from_name(const std::string& name, ComponentKind* kind);

class Component {
 public:
  virtual ~Component() = default;
};

}  // namespace c3reg
