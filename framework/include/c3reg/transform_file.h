// Reading a transform out of a result.yaml or gt.yaml ({params: [6], matrix_row_major: [16]} under a key).
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace c3reg {

// Reads `key` of the YAML file (its matrix_row_major, else its params). Error naming the file and key otherwise.
Eigen::Isometry3d read_transform_file(const std::string& path, const std::string& key);

}  // namespace c3reg
