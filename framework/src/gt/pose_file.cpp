// Reading and writing C3VD's pose.txt (see pose_file.h for the layout).
#include "c3reg/gt/pose_file.h"

#include <fstream>

#include "../text_fields.h"
#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/transform.h"

namespace c3reg::gt {

void write_c3vd_pose_file(const std::string& path, const std::vector<Eigen::Isometry3d>& T_world_camera) {
  std::string text;
  for (const auto& T : T_world_camera) {
    std::string line;
    for (double v : matrix_column_major(T)) line += (line.empty() ? "" : ",") + number_text(v, 17);
    text += line + '\n';
  }
  AtomicFile file(path);
  file.write(text);
  file.commit();
}

std::vector<Eigen::Isometry3d> read_c3vd_pose_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail_at(path, 0, "cannot open the pose file (missing or unreadable)");
  std::vector<Eigen::Isometry3d> poses;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    const std::vector<std::string> tokens = split_values(line);
    if (tokens.size() != 16)
      fail_at(path, line_number, "expected 16 values (a 4x4 matrix, column-major), found " + std::to_string(tokens.size()));
    std::vector<double> values(16);
    for (int k = 0; k < 16; ++k)
      if (!parse_double(tokens[k], &values[k]))
        fail_at(path, line_number, "value " + std::to_string(k + 1) + " of 16 ('" + tokens[k] + "') is not a number");
    poses.push_back(isometry_from_column_major(values, located(path, line_number, "pose matrix (column-major)")));
  }
  if (poses.empty()) fail_at(path, 0, "the pose file holds no pose (expected lines of 16 comma-separated values)");
  return poses;
}

}  // namespace c3reg::gt
