// Object-order renderer: every triangle of the mesh finds, through its projection onto a cube face about the camera,
// the few rays of the ray table that can hit it, and tests exactly those. The nearest hit per ray wins (a depth
// buffer), so the image is the raycaster's: the same first surface along the same rays, for any camera model.
//
// Why it exists: inside a tube a ray passes the bounding boxes of much of the tube before it hits the wall, so a
// BVH spends most of each ray in traversal. Here the cost is one setup per triangle near the view plus a few ray
// tests per pixel it covers, independent of the scene's shape.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "c3reg/renderer.h"
#include "pixel_bins.h"

namespace c3reg {

// Triangles culled together: a compact patch of the mesh (consecutive in Morton order) and a sphere holding it.
struct TriangleChunk {
  Eigen::Vector3f centre_model_mm;
  float radius_mm;
  uint32_t first, count;  // a range of the renderer's triangle order
};

class RasterRenderer final : public Renderer {
 public:
  // threads: the team of one render outside a parallel region (0 = OpenMP's default, every core); inside one (a
  // population scored in parallel) a render runs on its calling thread alone. chunk_triangles: triangles culled
  // together against the view by one bounding sphere.
  explicit RasterRenderer(int threads = 0, int chunk_triangles = 64, double rays_per_cell = 2.0);

  // Keeps a pointer to the mesh: it must stay alive and unchanged.
  void set_mesh(const Mesh& mesh) override;
  void render(const RayTable& rays, const Eigen::Isometry3d& T_model_camera, unsigned outputs,
              RenderResult* result) const override;

  // The bins of a ray table, built on first use and kept for the next renders with the same table (a registration
  // renders one table per stage thousands of times). Exposed for the tests.
  std::shared_ptr<const PixelBins> bins_for(const RayTable& rays) const;

 private:
  struct CachedBins {
    const void* rays_data;
    int width_px, height_px;
    uint64_t fingerprint;
    std::shared_ptr<const PixelBins> bins;
  };

  int threads_, chunk_triangles_;
  double rays_per_cell_;
  const Mesh* mesh_ = nullptr;
  std::vector<uint32_t> triangle_order_;  // face indices in spatial (Morton) order, chunk after chunk
  // In that order, each triangle's corners (model frame) and vertex indices, copied so that drawing streams through
  // memory instead of gathering vertices from all over the mesh.
  std::vector<Eigen::Vector3f> corners_model_mm_;
  std::vector<Eigen::Vector3i> corner_ids_;
  std::vector<TriangleChunk> chunks_;

  mutable std::mutex cache_mutex_;
  mutable std::vector<CachedBins> cache_;  // the most recently used last
};

}  // namespace c3reg
