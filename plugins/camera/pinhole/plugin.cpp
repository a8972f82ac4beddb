// Adapter: registers the `pinhole` camera (ideal perspective projection, no distortion).
#include <cstdio>

#include "c3reg/plugin.h"
#include "pinhole_camera.h"

namespace {

void register_all(c3reg::Registry& r) {
  using c3reg::ParamSpec;
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Camera;
  info.name = "pinhole";
  info.doc = "Ideal pinhole: [u, v] = [fx x / z + cx, fy y / z + cy]; 0-based pixels, z forward; no image for z <= 0.";
  info.params = {
      ParamSpec::Int("width_px", 640, 1, 65536, "image width (columns)"),
      ParamSpec::Int("height_px", 480, 1, 65536, "image height (rows)"),
      ParamSpec::Double("fx", 500.0, 1e-6, 1e7, "px", "focal length along u (columns)"),
      ParamSpec::Double("fy", 500.0, 1e-6, 1e7, "px", "focal length along v (rows)"),
      ParamSpec::Double("cx", 319.5, -1e5, 1e5, "px", "principal point column, 0-based (image centre = (W-1)/2)"),
      ParamSpec::Double("cy", 239.5, -1e5, 1e5, "px", "principal point row, 0-based (image centre = (H-1)/2)"),
  };
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<c3reg::PinholeCamera>(static_cast<int>(p.get_int("width_px")),
                                                  static_cast<int>(p.get_int("height_px")), p.get_double("fx"),
                                                  p.get_double("fy"), p.get_double("cx"), p.get_double("cy"));
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("pinhole", register_all)
