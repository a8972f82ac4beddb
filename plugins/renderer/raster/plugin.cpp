// Adapter: registers the `raster` renderer (object-order: each triangle tests the rays under its projection).
#include "c3reg/plugin.h"
#include "raster_renderer.h"

namespace {

void register_all(c3reg::Registry& r) {
  using c3reg::ParamSpec;
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::Renderer;
  info.name = "raster";
  info.doc =
      "Object-order renderer on the CPU: each triangle near the view tests the rays of the ray table under its "
      "projection onto a cube face about the camera, and the nearest hit per ray wins, so it draws the raycaster's "
      "image (z-depth in mm, triangle id, normal facing the camera, shading, hit point) for any camera model. "
      "Faster than a BVH where rays travel far inside a tube; no occlusion frames (use embree for rendergt).";
  info.params = {
      ParamSpec::Int("threads", 0, 0, 1024,
                     "threads of one render outside a parallel region; 0 = every core. A run's top-level `threads` "
                     "reaches it unless this section sets its own"),
      ParamSpec::Int("chunk_triangles", 64, 1, 65536,
                     "triangles culled against the view together, by one bounding sphere"),
      ParamSpec::Double("rays_per_cell", 2.0, 0.1, 64, "",
                        "average rays in a cell of the grid that sorts the rays on each cube face"),
  };
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<c3reg::RasterRenderer>(static_cast<int>(p.get_int("threads")),
                                                   static_cast<int>(p.get_int("chunk_triangles")),
                                                   p.get_double("rays_per_cell"));
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("raster", register_all)
