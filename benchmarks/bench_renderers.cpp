// The raster renderer against the Embree renderer on the same rays and poses, in one run: milliseconds per depth
// render of each, and how far their images agree (the raster renderer is meant to draw the raycaster's image).
//
//   bench_renderers MESH.obj [SCALE=0.125] [REPETITIONS=10] [CENTERLINE.txt]
//
// The camera is C3VD's Olympus omni model scaled by SCALE, at five points along the lumen (10 % to 90 % of the
// way), looking down it, as `bench_ray_rate` places its one camera. One thread for both renderers.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.h"
#include "c3reg/camera_model.h"
#include "c3reg/error.h"
#include "c3reg/machine.h"
#include "c3reg/mesh.h"
#include "c3reg/ray_table.h"
#include "c3reg/synth/trajectory.h"
#include "embree_renderer.h"
#include "raster_renderer.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MESH.obj [SCALE=0.125] [REPETITIONS=10] [CENTERLINE.txt]\n", argv[0]);
    return 2;
  }
  try {
    const std::string mesh_path = argv[1];
    const double scale = argc > 2 ? std::stod(argv[2]) : 0.125;
    const int repetitions = argc > 3 ? std::stoi(argv[3]) : 10;
    const std::string centerline = argc > 4 ? argv[4] : "";
    if (!(scale > 0 && scale <= 1) || repetitions < 1) c3reg::fail("SCALE must be in (0, 1] and REPETITIONS >= 1");
    omp_set_num_threads(1);
    const std::shared_ptr<const c3reg::CameraModel> camera = c3reg::bench::olympus_camera(scale);
    const c3reg::Mesh mesh = c3reg::load_obj(mesh_path);
    const c3reg::RayTable rays = c3reg::make_ray_table(*camera, cv::Mat());
    c3reg::EmbreeRenderer embree(c3reg::EmbreeBuildQuality::High, true, c3reg::kEmbreeAutoPacketWidth, 1);
    c3reg::RasterRenderer raster(1);
    embree.set_mesh(mesh);
    raster.set_mesh(mesh);

    std::printf("machine: %s\n", c3reg::machine_summary().c_str());
    std::printf("mesh: %s (%zu triangles)\n", mesh_path.c_str(), mesh.faces.size());
    std::printf("image: %dx%d (scale %g), one thread, medians of %d\n", rays.width_px, rays.height_px, scale,
                repetitions);
    {
      const auto bins = raster.bins_for(rays);
      const char* names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
      std::printf("rays per cube face (face coordinates' box):");
      for (int f = 0; f < 6; ++f) {
        const c3reg::CubeFace& face = bins->faces[f];
        if (face.empty()) continue;
        std::printf(" %s %zu [%.2f, %.2f]x[%.2f, %.2f]", names[f], face.pixel.size(), face.p0, face.p1, face.q0, face.q1);
      }
      std::printf("\n");
    }
    std::printf("%-9s %11s %11s %8s %10s %10s %12s %14s\n", "pose", "embree ms", "raster ms", "speedup", "hit px",
                "same hit", "other tri", "max |dz| mm");
    double embree_total = 0, raster_total = 0;
    long disagreeing_total = 0, hit_total = 0;
    for (double fraction : {0.1, 0.3, 0.5, 0.7, 0.9}) {
      const Eigen::Isometry3d pose = c3reg::synth::pose_down_lumen(mesh, centerline, fraction);
      c3reg::RenderResult a, b;
      const unsigned outputs = c3reg::kRenderDepth | c3reg::kRenderPrimitive;
      const double embree_ms = c3reg::bench::median_ms([&] { embree.render(rays, pose, outputs, &a); }, repetitions);
      const double raster_ms = c3reg::bench::median_ms([&] { raster.render(rays, pose, outputs, &b); }, repetitions);
      // Agreement: hit against miss is a disagreement; a hit on another triangle counts only where the depths differ
      // by more than 1 µm (a ray through a shared edge may take either triangle).
      long hits = 0, hit_mismatch = 0, other_triangle = 0;
      double max_dz = 0;
      for (int v = 0; v < rays.height_px; ++v)
        for (int u = 0; u < rays.width_px; ++u) {
          const int32_t pa = a.primitive_id.at<int32_t>(v, u), pb = b.primitive_id.at<int32_t>(v, u);
          if (pa >= 0) ++hits;
          if ((pa >= 0) != (pb >= 0)) {
            ++hit_mismatch;
            continue;
          }
          if (pa < 0) continue;
          const double dz = std::abs(a.depth_mm.at<float>(v, u) - b.depth_mm.at<float>(v, u));
          if (pa != pb && dz > 1e-3) ++other_triangle;
          max_dz = std::max(max_dz, dz);
        }
      std::printf("%-9.1f %11.2f %11.2f %7.1fx %10ld %10ld %12ld %14.2e\n", fraction, embree_ms, raster_ms,
                  embree_ms / raster_ms, hits, hits - hit_mismatch, other_triangle, max_dz);
      embree_total += embree_ms;
      raster_total += raster_ms;
      disagreeing_total += hit_mismatch + other_triangle;
      hit_total += hits;
    }
    std::printf("all poses: embree %.2f ms, raster %.2f ms a render (%.1fx); %ld of %ld hit pixels disagree\n",
                embree_total / 5, raster_total / 5, embree_total / raster_total, disagreeing_total, hit_total);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_renderers: %s\n", e.what());
    return 1;
  }
  return 0;
}
