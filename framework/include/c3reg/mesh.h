// Triangle mesh in model coordinates (mm). The renderer builds its BVH from this once per run.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace c3reg {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices_mm;  // model frame
  std::vector<Eigen::Vector3i> faces;        // counter-clockwise vertex indices (0-based)
  // Optional per-vertex colour in [0, 1] (used by the synthetic texture); empty when absent.
  std::vector<Eigen::Vector3f> vertex_colors;

  std::size_t triangle_count() const { return faces.size(); }
};

// Wavefront OBJ through tinyobjloader; polygons are triangulated. Throws Error naming the file (and line where
// the parser gives one) on a missing file, a malformed line, an index out of range or an empty mesh.
Mesh load_obj(const std::string& path);
// Writes v/f lines (with vertex colours as "v x y z r g b" when present). Written to a temporary name and
// renamed, so an existing file is never half-overwritten.
void save_obj(const Mesh& mesh, const std::string& path);

// What every renderer's set_mesh needs before it builds anything: at least one face and one vertex, and every
// index in range (a BVH builder or a rasterizer would read past the vertices otherwise). Throws Error prefixed with
// `who` ("embree", "raster"), naming the first bad face and its index.
void check_renderable(const Mesh& mesh, const std::string& who);

}  // namespace c3reg
