// Coverage accumulation and its files (OBJ with C3VD's binary texture, PLY with face colours, a YAML summary).
#include "c3reg/gt/coverage.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <cstring>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/image_io.h"

namespace c3reg::gt {

namespace {

struct Rgb {
  uint8_t r, g, b;
};
constexpr Rgb kObservedColour{200, 200, 200}, kUnobservedColour{220, 30, 30};  // the paper marks missed regions red

void append(std::string* out, const char* fmt, double a, double b, double c) {
  char line[128];
  const int n = std::snprintf(line, sizeof line, fmt, a, b, c);
  out->append(line, static_cast<std::size_t>(n));
}

void write_obj(const Mesh& mesh, const std::vector<uint8_t>& observed, const std::string& dir) {
  std::string text = "# c3reg coverage map: texel 1 (u = 0.25) = observed, texel 2 (u = 0.75) = unobserved\n"
                     "mtllib coverage_mesh.mtl\n";
  text.reserve(64 * (mesh.vertices_mm.size() + mesh.faces.size()));
  for (const auto& v : mesh.vertices_mm) append(&text, "v %.6g %.6g %.6g\n", v.x(), v.y(), v.z());
  text += "vt 0.25 0.5\nvt 0.75 0.5\n";
  int current = -1;
  char line[96];
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const int label = observed[f] ? 1 : 2;
    if (label != current) {
      text += label == 1 ? "usemtl observed\n" : "usemtl unobserved\n";
      current = label;
    }
    const Eigen::Vector3i& face = mesh.faces[f];
    const int n = std::snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d\n", face[0] + 1, label, face[1] + 1, label,
                                face[2] + 1, label);
    text.append(line, static_cast<std::size_t>(n));
  }
  AtomicFile obj(join_path(dir, "coverage_mesh.obj"));
  obj.write(text);
  obj.commit();

  std::string mtl;
  for (const auto& [name, c] : {std::pair{"observed", kObservedColour}, std::pair{"unobserved", kUnobservedColour}}) {
    mtl += std::string("newmtl ") + name + "\n";
    append(&mtl, "Kd %.4f %.4f %.4f\n", c.r / 255.0, c.g / 255.0, c.b / 255.0);
    mtl += "map_Kd coverage_texture.png\n";
  }
  AtomicFile mtl_file(join_path(dir, "coverage_mesh.mtl"));
  mtl_file.write(mtl);
  mtl_file.commit();

  cv::Mat texture(1, 2, CV_8UC3);
  texture.at<cv::Vec3b>(0, 0) = cv::Vec3b(kObservedColour.b, kObservedColour.g, kObservedColour.r);
  texture.at<cv::Vec3b>(0, 1) = cv::Vec3b(kUnobservedColour.b, kUnobservedColour.g, kUnobservedColour.r);
  write_image(join_path(dir, "coverage_texture.png"), texture);
}

template <class T>
void put(std::string* out, T value) {  // little-endian on every machine this builds for (x86-64, aarch64)
  out->append(reinterpret_cast<const char*>(&value), sizeof value);
}

void write_ply(const Mesh& mesh, const std::vector<uint8_t>& observed, const std::string& dir) {
  std::string data = "ply\nformat binary_little_endian 1.0\n"
                     "comment c3reg coverage map: coverage 1 = observed, 2 = unobserved (C3VD's labels)\n"
                     "element vertex " + std::to_string(mesh.vertices_mm.size()) +
                     "\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face " + std::to_string(mesh.faces.size()) +
                     "\nproperty list uchar int vertex_indices\nproperty uchar red\nproperty uchar green\n"
                     "property uchar blue\nproperty uchar coverage\nend_header\n";
  data.reserve(data.size() + 12 * mesh.vertices_mm.size() + 17 * mesh.faces.size());
  for (const auto& v : mesh.vertices_mm)
    for (int i = 0; i < 3; ++i) put<float>(&data, v[i]);
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    put<uint8_t>(&data, 3);
    for (int i = 0; i < 3; ++i) put<int32_t>(&data, mesh.faces[f][i]);
    const Rgb c = observed[f] ? kObservedColour : kUnobservedColour;
    put<uint8_t>(&data, c.r);
    put<uint8_t>(&data, c.g);
    put<uint8_t>(&data, c.b);
    put<uint8_t>(&data, observed[f] ? kCoverageObserved : kCoverageUnobserved);
  }
  AtomicFile ply(join_path(dir, "coverage_mesh.ply"));
  ply.write(data);
  ply.commit();
}

}  // namespace

CoverageMap::CoverageMap(std::size_t face_count, double max_depth_mm)
    : observed_(face_count, 0), max_depth_mm_(max_depth_mm) {}

void CoverageMap::add_frame(const cv::Mat& primitive_id, const cv::Mat& depth_mm) {
  if (primitive_id.type() != CV_32S || depth_mm.type() != CV_32F || primitive_id.size() != depth_mm.size())
    fail("coverage: expected a CV_32S primitive-id and a CV_32F depth render of one size");
  for (int v = 0; v < primitive_id.rows; ++v)
    for (int u = 0; u < primitive_id.cols; ++u) {
      const int32_t id = primitive_id.at<int32_t>(v, u);
      const float z = depth_mm.at<float>(v, u);
      if (id < 0 || !(z > 0.f && z <= max_depth_mm_)) continue;
      if (static_cast<std::size_t>(id) >= observed_.size())
        fail("coverage: primitive id " + std::to_string(id) + " is beyond the mesh's " +
             std::to_string(observed_.size()) + " faces");
      observed_[id] = 1;
    }
}

CoverageSummary summarize_coverage(const Mesh& mesh, const std::vector<uint8_t>& observed) {
  CoverageSummary s;
  s.faces_total = mesh.faces.size();
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& face = mesh.faces[f];
    const Eigen::Vector3d a = mesh.vertices_mm[face[0]].cast<double>(), b = mesh.vertices_mm[face[1]].cast<double>(),
                          c = mesh.vertices_mm[face[2]].cast<double>();
    const double area = 0.5 * (b - a).cross(c - a).norm();
    s.area_total_mm2 += area;
    if (observed[f]) {
      ++s.faces_observed;
      s.area_observed_mm2 += area;
    }
  }
  return s;
}

void write_coverage(const Mesh& mesh, const std::vector<uint8_t>& observed, const std::string& dir,
                    const std::string& yaml_comment) {
  if (observed.size() != mesh.faces.size())
    fail("coverage: " + std::to_string(observed.size()) + " labels for a mesh of " +
         std::to_string(mesh.faces.size()) + " faces");
  write_obj(mesh, observed, dir);
  write_ply(mesh, observed, dir);
  const CoverageSummary s = summarize_coverage(mesh, observed);
  YAML::Node y;
  y["faces_total"] = s.faces_total;
  y["faces_observed"] = s.faces_observed;
  y["area_total_mm2"] = s.area_total_mm2;
  y["area_observed_mm2"] = s.area_observed_mm2;
  y["observed_fraction_area"] = s.observed_fraction_area();
  y["observed_fraction_faces"] = s.faces_total ? static_cast<double>(s.faces_observed) / s.faces_total : 0.0;
  AtomicFile report(join_path(dir, "coverage.yaml"));
  report.write("# " + yaml_comment + "\n" + yaml_text(y));
  report.commit();
}

}  // namespace c3reg::gt
