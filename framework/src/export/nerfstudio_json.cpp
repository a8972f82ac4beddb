// nerfstudio's dataset format (docs.nerf.studio, "Data conventions"): transforms.json with shared OPENCV
// intrinsics and a camera-to-world OpenGL transform per frame, and sparse_pc.ply, the points its splatfacto
// starts from, in the same coordinates (metres).
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/export/camera_conventions.h"
#include "exported_scene.h"

namespace c3reg::export_detail {

void write_nerfstudio(const std::string& dir, const ExportedScene& scene, const std::string& mask_path,
                      double depth_unit_scale_factor) {
  const std::array<double, 4> k = colmap_pinhole_params(scene.pinhole);
  nlohmann::ordered_json j;
  j["camera_model"] = "OPENCV";
  j["fl_x"] = k[0];
  j["fl_y"] = k[1];
  j["cx"] = k[2];
  j["cy"] = k[3];
  j["w"] = scene.pinhole.width_px;
  j["h"] = scene.pinhole.height_px;
  for (const char* d : {"k1", "k2", "p1", "p2"}) j[d] = 0.0;
  j["ply_file_path"] = "sparse_pc.ply";
  // nerfstudio takes this factor on its command line, not from this file (see docs/exports.md); it is here so the
  // file says what its depth images mean.
  j["depth_unit_scale_factor"] = depth_unit_scale_factor;
  nlohmann::ordered_json frames = nlohmann::ordered_json::array();
  for (const ExportedFrame& f : scene.frames) {
    const Eigen::Matrix4d m = nerfstudio_transform_matrix(f.T_world_camera);
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    frames.push_back({{"file_path", "images/" + f.name},
                      {"transform_matrix", rows},
                      {"depth_file_path", "depth/" + f.name},
                      {"mask_path", mask_path},
                      {"c3reg_frame", f.frame}});
  }
  j["frames"] = frames;
  // nlohmann writes doubles with 17 significant digits where needed (round trip).
  write_file_atomically(join_path(dir, "transforms.json"), j.dump(2) + "\n");

  long count = 0;
  for (const auto& f : scene.frames) count += static_cast<long>(f.points.size());
  std::string ply = "ply\nformat ascii 1.0\ncomment c3reg export: the observed surface, metres, nerfstudio's world\n"
                    "element vertex " + std::to_string(count) + "\n"
                    "property double x\nproperty double y\nproperty double z\n"
                    "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
  for (const auto& f : scene.frames)
    for (const SurfacePoint& s : f.points) {
      const Eigen::Vector3d X = s.X_world_mm / 1000.0;
      ply += number_text(X.x(), 17) + " " + number_text(X.y(), 17) + " " + number_text(X.z(), 17) + " " +
             std::to_string(s.rgb[0]) + " " + std::to_string(s.rgb[1]) + " " + std::to_string(s.rgb[2]) + "\n";
    }
  write_file_atomically(join_path(dir, "sparse_pc.ply"), ply);
}

}  // namespace c3reg::export_detail
