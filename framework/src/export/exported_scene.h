// What `c3reg export` has gathered before writing a format: the pinhole camera, each frame's pose and the surface
// points sampled from its depth. Internal to the export job and its two writers.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "c3reg/recording/undistort.h"

namespace c3reg::export_detail {

// A point of the observed surface, seen at `pixel` (c3reg's convention) of the frame that sampled it.
struct SurfacePoint {
  Eigen::Vector3d X_world_mm;
  std::array<std::uint8_t, 3> rgb{};
  Eigen::Vector2d pixel;
};

struct ExportedFrame {
  int frame = 0;                  // the sequence's frame index
  std::string name;               // images/<name>, depth/<name>
  Eigen::Isometry3d T_world_camera = Eigen::Isometry3d::Identity();  // mm, the mesh's frame (rendergt's pose.txt)
  std::vector<SurfacePoint> points;  // sampled from this frame's depth
};

struct ExportedScene {
  PinholeIntrinsics pinhole;
  std::vector<ExportedFrame> frames;
};

// sparse/0/cameras.txt, images.txt and points3D.txt into `sparse_dir`: one PINHOLE camera, every frame an image,
// every surface point a 3D point observed once, by the image that sampled it.
void write_colmap_model(const std::string& sparse_dir, const ExportedScene& scene);

// transforms.json (OPENCV camera, no distortion; per frame its image, depth and the mask `mask_path`) and
// sparse_pc.ply (the surface points in metres) into `dir`.
void write_nerfstudio(const std::string& dir, const ExportedScene& scene, const std::string& mask_path,
                      double depth_unit_scale_factor);

}  // namespace c3reg::export_detail
