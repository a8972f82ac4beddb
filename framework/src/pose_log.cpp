// Reading, interpolating and writing robot pose logs (see pose_log.h for the format).
#include "c3reg/pose_log.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/transform.h"
#include "text_fields.h"

namespace c3reg {
namespace {

constexpr int kValuesPerLine = 17;  // time + 16 matrix entries

}  // namespace

PoseLog::PoseLog(const std::string& path) : path_(path) {
  std::ifstream in(path);
  if (!in) fail_at(path, 0, "cannot open the pose log (missing or unreadable)");
  std::string line;
  int line_number = 0;
  int previous_line = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const auto first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;

    const std::vector<std::string> tokens = split_values(line);
    if (tokens.size() != kValuesPerLine)
      fail_at(path, line_number,
              "expected 17 values (time + 16 matrix entries), found " + std::to_string(tokens.size()));
    double values[kValuesPerLine];
    for (int k = 0; k < kValuesPerLine; ++k)
      if (!parse_double(tokens[k], &values[k]))
        fail_at(path, line_number, "value " + std::to_string(k + 1) + " of 17 ('" + tokens[k] + "') is not a number");

    const double time_s = values[0];
    if (!times_s_.empty() && !(time_s > times_s_.back()))
      fail_at(path, line_number,
              "time " + number_text(time_s, 17) + " s is not after the previous sample's " + number_text(times_s_.back(), 17) +
                  " s (line " + std::to_string(previous_line) + "); timestamps must increase");
    const std::vector<double> matrix(values + 1, values + kValuesPerLine);
    poses_.push_back(isometry_from_column_major(matrix, located(path, line_number, "pose matrix (column-major)")));
    times_s_.push_back(time_s);
    previous_line = line_number;
  }
  if (in.bad()) fail_at(path, 0, "read error in the pose log");
  if (times_s_.empty()) fail_at(path, 0, "the pose log holds no sample (expected lines 'time,16 matrix values')");
}

Eigen::Isometry3d PoseLog::at(double time_s) const {
  if (!(time_s >= times_s_.front() && time_s <= times_s_.back()))
    fail_at(path_, 0,
            "time " + number_text(time_s, 17) + " s is outside the pose log's range [" + number_text(times_s_.front(), 17) +
                ", " + number_text(times_s_.back(), 17) + "] s");
  // First sample strictly after time_s; the last sample itself is returned as is.
  const auto upper = std::upper_bound(times_s_.begin(), times_s_.end(), time_s);
  if (upper == times_s_.end()) return poses_.back();
  const std::size_t i1 = static_cast<std::size_t>(upper - times_s_.begin());
  const std::size_t i0 = i1 - 1;
  const double w = (time_s - times_s_[i0]) / (times_s_[i1] - times_s_[i0]);

  const Eigen::Quaterniond q0(poses_[i0].linear()), q1(poses_[i1].linear());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q0.slerp(w, q1).toRotationMatrix();  // Eigen's slerp takes the shorter arc
  T.translation() = (1.0 - w) * poses_[i0].translation() + w * poses_[i1].translation();
  return T;
}

void write_pose_log(const std::string& path, const std::vector<double>& times_s,
                    const std::vector<Eigen::Isometry3d>& poses) {
  if (times_s.size() != poses.size())
    fail_at(path, 0,
            "cannot write a pose log with " + std::to_string(times_s.size()) + " times and " +
                std::to_string(poses.size()) + " poses");
  if (times_s.empty()) fail_at(path, 0, "cannot write an empty pose log (it could not be read back)");
  for (std::size_t i = 1; i < times_s.size(); ++i)
    if (!(times_s[i] > times_s[i - 1]))
      fail_at(path, 0,
              "cannot write a pose log whose times do not increase (sample " + std::to_string(i) + ": " +
                  number_text(times_s[i], 17) + " s after " + number_text(times_s[i - 1], 17) + " s)");

  AtomicFile file(path);
  for (std::size_t i = 0; i < times_s.size(); ++i) {
    std::string line = number_text(times_s[i], 17);
    for (double v : matrix_column_major(poses[i])) line += ',' + number_text(v, 17);
    file.write(line + '\n');
  }
  file.commit();
}

}  // namespace c3reg
