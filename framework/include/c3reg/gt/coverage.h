// The sequence's coverage map (the paper's Figure "coverage"): which mesh faces the camera saw in any frame.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "c3reg/mesh.h"

namespace c3reg::gt {

// C3VD's labels of the coverage texture.
constexpr uint8_t kCoverageObserved = 1, kCoverageUnobserved = 2;

class CoverageMap {
 public:
  // max_depth_mm: a face counts as observed only where it is seen at 0 < z-depth <= this (what the depth frames
  // encode), so a far face a few pixels wide does not count as inspected.
  CoverageMap(std::size_t face_count, double max_depth_mm);
  // primitive_id: CV_32S (-1 = no hit), depth_mm: CV_32F, both of one render (inactive pixels have no hit).
  void add_frame(const cv::Mat& primitive_id, const cv::Mat& depth_mm);
  const std::vector<uint8_t>& observed() const { return observed_; }  // 1 = seen in some frame, 0 = never

 private:
  std::vector<uint8_t> observed_;
  double max_depth_mm_;
};

struct CoverageSummary {
  std::size_t faces_total = 0, faces_observed = 0;
  double area_total_mm2 = 0, area_observed_mm2 = 0;
  double observed_fraction_area() const { return area_total_mm2 > 0 ? area_observed_mm2 / area_total_mm2 : 0; }
};
CoverageSummary summarize_coverage(const Mesh& mesh, const std::vector<uint8_t>& observed);

// Writes into dir, each file whole or not at all:
//   coverage_mesh.obj (+ .mtl, coverage_texture.png): the mesh, faces in their original order, each textured by
//     C3VD's binary coverage texture (texel 1 = observed, light grey; texel 2 = unobserved, red) and with a
//     material per label, so viewers that ignore textures colour it too;
//   coverage_mesh.ply: binary PLY with per-face red/green/blue (the standard face-colour properties) and the label;
//   coverage.yaml: face and area counts and the observed fraction of the surface.
void write_coverage(const Mesh& mesh, const std::vector<uint8_t>& observed, const std::string& dir,
                    const std::string& yaml_comment);

}  // namespace c3reg::gt
