// check_renderable: the input checks both renderers ran, each with its own copy, before building from a mesh.
#include <string>

#include "c3reg/error.h"
#include "c3reg/mesh.h"

namespace c3reg {

void check_renderable(const Mesh& mesh, const std::string& who) {
  if (mesh.faces.empty() || mesh.vertices_mm.empty()) {
    fail(who + ": the mesh is empty (" + std::to_string(mesh.vertices_mm.size()) + " vertices, " +
         std::to_string(mesh.faces.size()) + " faces)");
  }
  const long vertex_count = static_cast<long>(mesh.vertices_mm.size());
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& face = mesh.faces[f];
    if (face.minCoeff() < 0 || face.maxCoeff() >= vertex_count) {
      fail(who + ": face " + std::to_string(f) + " has vertex index " +
           std::to_string(face.minCoeff() < 0 ? face.minCoeff() : face.maxCoeff()) + " outside [0, " +
           std::to_string(vertex_count) + ")");
    }
  }
}

}  // namespace c3reg
