// Transforms stored in YAML results and ground-truth files.
#include "c3reg/transform_file.h"

#include <yaml-cpp/yaml.h>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/transform.h"

namespace c3reg {

namespace {

Eigen::Isometry3d transform_from_node(const std::string& path, const std::string& key, const YAML::Node& node) {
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

}  // namespace

Eigen::Isometry3d read_transform_file(const std::string& path, const std::string& key) {
  std::string found;
  return read_transform_file(path, std::vector<std::string>{key}, &found);
}

Eigen::Isometry3d read_transform_file(const std::string& path, const std::vector<std::string>& keys,
                                      std::string* found_key) {
  return transform_in_yaml(load_yaml_file(path, "file"), path, keys, found_key);
}

Eigen::Isometry3d transform_in_yaml(const YAML::Node& root, const std::string& path, const std::string& key) {
  std::string found;
  return transform_in_yaml(root, path, std::vector<std::string>{key}, &found);
}

Eigen::Isometry3d transform_in_yaml(const YAML::Node& root, const std::string& path,
                                    const std::vector<std::string>& keys, std::string* found_key) {
  // yaml-cpp's operator[] throws on a scalar, with a message that names neither the file nor what belongs there.
  if (!root.IsMap())
    fail(path + ": expected a mapping with " + keys.front() + ": {matrix_row_major: [16 values]} at the top level");
  std::string names;
  for (const auto& key : keys) {
    if (const YAML::Node node = root[key]) {
      *found_key = key;
      return transform_from_node(path, key, node);
    }
    names += (names.empty() ? "'" : " or '") + key + "'";
  }
  fail(path + ": has no " + names + " (expected " + keys.front() + ": {matrix_row_major: [16 values]})");
}

YAML::Node transform_yaml(const Eigen::Isometry3d& T) {
  YAML::Node node;
  TransformParams p = params_from_transform(T);
  std::vector<double> params(p.data(), p.data() + 6);
  node["params"] = params;
  node["params"].SetStyle(YAML::EmitterStyle::Flow);
  node["matrix_row_major"] = matrix_row_major(T);
  node["matrix_row_major"].SetStyle(YAML::EmitterStyle::Flow);
  return node;
}

}  // namespace c3reg
