// Reading a transform out of a result.yaml or gt.yaml ({params: [6], matrix_row_major: [16]} under a key).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace c3reg {

// Reads `key` of the YAML file (its matrix_row_major, else its params). Error naming the file and key otherwise.
Eigen::Isometry3d read_transform_file(const std::string& path, const std::string& key);
// The first of `keys` the file has (its name in *found_key); Error naming the file and every key when it has none.
Eigen::Isometry3d read_transform_file(const std::string& path, const std::vector<std::string>& keys,
                                      std::string* found_key);
// The same for a file already loaded as `root` (path names it in errors).
Eigen::Isometry3d transform_in_yaml(const YAML::Node& root, const std::string& path, const std::string& key);
Eigen::Isometry3d transform_in_yaml(const YAML::Node& root, const std::string& path,
                                    const std::vector<std::string>& keys, std::string* found_key);
// {params: [6] (C3VD's modelTransform convention), matrix_row_major: [16]}, the form the readers accept.
YAML::Node transform_yaml(const Eigen::Isometry3d& T);

}  // namespace c3reg
