// Reading and writing C3VD's pose.txt (see pose_file.h for the layout).
#include "c3reg/gt/pose_file.h"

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
  std::vector<Eigen::Isometry3d> poses;
  read_number_lines(path, "pose file", 16, "a 4x4 matrix, column-major",
                    [&](int line_number, const std::vector<double>& values) {
                      poses.push_back(isometry_from_column_major(
                          values, located(path, line_number, "pose matrix (column-major)")));
                    });
  if (poses.empty()) fail_at(path, 0, "the pose file holds no pose (expected lines of 16 comma-separated values)");
  return poses;
}

}  // namespace c3reg::gt
