// Transforms stored in YAML results and ground-truth files.
#include "c3reg/transform_file.h"

#include <yaml-cpp/yaml.h>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/transform.h"

namespace c3reg {

Eigen::Isometry3d read_transform_file(const std::string& path, const std::string& key) {
  if (!path_exists(path)) fail(path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    fail_at(path, e.mark.line + 1, "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    fail(path + ": cannot read: " + e.what());
  }
  YAML::Node node = root[key];
  if (!node) fail(path + ": has no '" + key + "' (expected " + key + ": {matrix_row_major: [16 values]})");
  try {
    if (node["matrix_row_major"])
      return isometry_from_row_major(node["matrix_row_major"].as<std::vector<double>>(),
                                     path + ":" + std::to_string(node["matrix_row_major"].Mark().line + 1) + ": " + key);
    if (node["params"]) {
      auto p = node["params"].as<std::vector<double>>();
      if (p.size() != 6) fail_at(path, node["params"].Mark().line + 1, key + ".params: expected 6 values");
      TransformParams tp;
      for (int i = 0; i < 6; ++i) tp[i] = p[i];
      return transform_from_params(tp);
    }
  } catch (const YAML::Exception& e) {
    fail_at(path, node.Mark().line + 1, key + ": expected numbers: " + e.what());
  }
  fail_at(path, node.Mark().line + 1, key + ": expected matrix_row_major: [16 values] or params: [6 values]");
}

}  // namespace c3reg
