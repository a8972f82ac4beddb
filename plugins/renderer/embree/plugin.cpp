// Adapter: registers the `embree` renderer (Embree 3 raycasting, BVH built once, model transform applied to rays).
#include <cstdio>

#include "c3reg/plugin.h"
#include "embree_renderer.h"

namespace {

c3reg::EmbreeBuildQuality build_quality_from_name(const std::string& name) {
  if (name == "low") return c3reg::EmbreeBuildQuality::Low;
  if (name == "medium") return c3reg::EmbreeBuildQuality::Medium;
  return c3reg::EmbreeBuildQuality::High;
}

void register_all(c3reg::Registry& r) {
  using c3reg::ParamSpec;
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Renderer;
  info.name = "embree";
  info.doc =
      "Embree 3 raycaster: z-depth (mm), triangle id, camera-frame normal facing the camera, shading "
      "0.1 + 0.9 |cos(ray, normal)|, model-frame hit point. The BVH is built once; each render moves the rays by "
      "T_model_camera. Tiles of the image run in parallel (serially inside an outer parallel region).";
  info.params = {
      ParamSpec::Choice("build_quality", "high", {"low", "medium", "high"},
                        "BVH builder: high = spatial splits (SBVH), slowest build, fastest render"),
      ParamSpec::Bool("robust", true,
                      "watertight triangle tests: no rays slipping through shared edges (about 5% slower)"),
      ParamSpec::Choice("packet_width", "auto", {"auto", "4", "8", "16"},
                        "rays per Embree packet; auto = widest the CPU traces natively"),
      ParamSpec::Int("threads", 0, 0, 1024,
                     "threads of one render outside a parallel region; 0 = every core. A run's top-level `threads` "
                     "reaches it unless this section sets its own"),
  };
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    const std::string& width = p.get_string("packet_width");
    return std::make_unique<c3reg::EmbreeRenderer>(build_quality_from_name(p.get_string("build_quality")),
                                                   p.get_bool("robust"),
                                                   width == "auto" ? c3reg::kEmbreeAutoPacketWidth : std::stoi(width),
                                                   static_cast<int>(p.get_int("threads")));
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("embree", register_all)
