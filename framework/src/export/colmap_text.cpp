// COLMAP's text model (https://colmap.github.io/format.html): cameras.txt, images.txt, points3D.txt. Numbers are
// written with 17 significant digits, so reading them gives back the same doubles.
#include <string>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/export/camera_conventions.h"
#include "exported_scene.h"

namespace c3reg::export_detail {

namespace {

std::string g17(double v) { return number_text(v, 17); }

}  // namespace

void write_colmap_model(const std::string& sparse_dir, const ExportedScene& scene) {
  make_dirs(sparse_dir);
  long total_points = 0;
  for (const auto& f : scene.frames) total_points += static_cast<long>(f.points.size());

  const std::array<double, 4> k = colmap_pinhole_params(scene.pinhole);
  write_file_atomically(join_path(sparse_dir, "cameras.txt"),
                        "# Camera list with one line of data per camera:\n"
                        "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n"
                        "# Number of cameras: 1\n"
                        "1 PINHOLE " + std::to_string(scene.pinhole.width_px) + " " +
                            std::to_string(scene.pinhole.height_px) + " " + g17(k[0]) + " " + g17(k[1]) + " " +
                            g17(k[2]) + " " + g17(k[3]) + "\n");

  // Image ids from 1 in frame order; point ids from 1 in the order the frames sampled them.
  std::string images = "# Image list with two lines of data per image:\n"
                       "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
                       "#   POINTS2D[] as (X, Y, POINT3D_ID)\n"
                       "# Number of images: " + std::to_string(scene.frames.size()) + "\n";
  std::string points = "# 3D point list with one line of data per point:\n"
                       "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as (IMAGE_ID, POINT2D_IDX)\n"
                       "# Number of points: " + std::to_string(total_points) + "\n";
  long point_id = 1;
  for (std::size_t i = 0; i < scene.frames.size(); ++i) {
    const ExportedFrame& f = scene.frames[i];
    const ColmapPose p = colmap_pose(f.T_world_camera);
    const std::string image_id = std::to_string(i + 1);
    images += image_id + " " + g17(p.q_camera_world.w()) + " " + g17(p.q_camera_world.x()) + " " +
              g17(p.q_camera_world.y()) + " " + g17(p.q_camera_world.z()) + " " + g17(p.t_camera_world.x()) + " " +
              g17(p.t_camera_world.y()) + " " + g17(p.t_camera_world.z()) + " 1 " + f.name + "\n";
    std::string observations;
    for (std::size_t j = 0; j < f.points.size(); ++j, ++point_id) {
      const SurfacePoint& s = f.points[j];
      // The surface point is exact (rendered depth through the exported camera): its reprojection error is 0.
      observations += (j ? " " : "") + g17(s.pixel.x() + 0.5) + " " + g17(s.pixel.y() + 0.5) + " " +
                      std::to_string(point_id);
      points += std::to_string(point_id) + " " + g17(s.X_world_mm.x()) + " " + g17(s.X_world_mm.y()) + " " +
                g17(s.X_world_mm.z()) + " " + std::to_string(s.rgb[0]) + " " + std::to_string(s.rgb[1]) + " " +
                std::to_string(s.rgb[2]) + " 0 " + image_id + " " + std::to_string(j) + "\n";
    }
    images += observations + "\n";
  }
  write_file_atomically(join_path(sparse_dir, "images.txt"), images);
  write_file_atomically(join_path(sparse_dir, "points3D.txt"), points);
}

}  // namespace c3reg::export_detail
