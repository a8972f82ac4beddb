// Reading, interpolating and writing robot pose logs (see pose_log.h for the format).
#include "c3reg/pose_log.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/transform.h"
#include "text_fields.h"

namespace c3reg {
namespace {

constexpr int kValuesPerLine = 17;  // time + 16 matrix entries

std::string lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// `time,missing` or `time` and 16 nan: the tracker had no pose at that time.
bool is_missing_sample(const std::vector<std::string>& tokens) {
  if (tokens.size() == 2) return lower(tokens[1]) == "missing";
  if (static_cast<int>(tokens.size()) != kValuesPerLine) return false;
  for (std::size_t k = 1; k < tokens.size(); ++k)
    if (lower(tokens[k]) != "nan") return false;
  return true;
}

}  // namespace

PoseLog::PoseLog(const std::string& path, PoseMatrixOrder order, double untimed_frame_rate_hz) : path_(path) {
  const bool column_major = order == PoseMatrixOrder::ColumnMajor;
  // A log in the other order fails the rigidity check (its translation lands in the bottom row); say so.
  auto read_matrix = [&](int line_number, const std::vector<double>& m) {
    const std::string where = located(path, line_number, std::string("pose matrix (") +
                                                             (column_major ? "column" : "row") + "-major)");
    try {
      return column_major ? isometry_from_column_major(m, where) : isometry_from_row_major(m, where);
    } catch (const Error& e) {
      try {
        column_major ? isometry_from_row_major(m, where) : isometry_from_column_major(m, where);
      } catch (const Error&) {
        throw e;
      }
      fail(std::string(e.what()) + "; the values are a rigid matrix read " + (column_major ? "row" : "column") +
           " by " + (column_major ? "row" : "column") + ": if the log is " + (column_major ? "row" : "column") +
           "-major, set sequence.pose_log_order: " + (column_major ? "row_major" : "column_major"));
    }
  };
  int previous_line = 0;
  double previous_time_s = 0;  // of any sample, missing ones included: every timestamp must increase
  auto check_time = [&](int line_number, double time_s) {
    if (previous_line > 0 && !(time_s > previous_time_s))
      fail_at(path, line_number,
              "time " + number_text(time_s, 17) + " s is not after the previous sample's " +
                  number_text(previous_time_s, 17) + " s (line " + std::to_string(previous_line) +
                  "); timestamps must increase");
    previous_line = line_number;
    previous_time_s = time_s;
  };
  int timed_line = 0, untimed_line = 0;  // the first line of each kind, to name both when a log mixes them
  auto line_kind = [&](int line_number, bool timed) {
    int& first = timed ? timed_line : untimed_line;
    if (first == 0) first = line_number;
    if (timed_line > 0 && untimed_line > 0)
      fail_at(path, line_number,
              "the log mixes lines with a time (line " + std::to_string(timed_line) + ") and lines of 16 matrix "
              "values without one (line " + std::to_string(untimed_line) + "); give every line a time, or none");
  };
  read_number_lines(
      path, "pose log", kValuesPerLine,
      untimed_frame_rate_hz > 0 ? "time + 16 matrix entries, 16 matrix entries, or time,missing"
                                : "time + 16 matrix entries, or time,missing",
      [&](int line_number, const std::vector<double>& values) {
        line_kind(line_number, true);
        check_time(line_number, values[0]);
        const std::vector<double> matrix(values.begin() + 1, values.end());
        poses_.push_back(read_matrix(line_number, matrix));
        times_s_.push_back(values[0]);
      },
      [&](int line_number, const std::vector<std::string>& tokens) {
        if (untimed_frame_rate_hz > 0 && tokens.size() == 16) {
          std::vector<double> matrix(16);
          for (std::size_t k = 0; k < 16; ++k)
            if (!parse_double(tokens[k], &matrix[k]))
              fail_at(path, line_number,
                      "value " + std::to_string(k + 1) + " of 16 ('" + tokens[k] + "') is not a number");
          line_kind(line_number, false);
          const double time_s = static_cast<double>(poses_.size()) / untimed_frame_rate_hz;
          check_time(line_number, time_s);
          poses_.push_back(read_matrix(line_number, matrix));
          times_s_.push_back(time_s);
          return true;
        }
        if (!is_missing_sample(tokens)) return false;
        line_kind(line_number, true);  // a missing sample has its time too
        double time_s = 0;
        if (!parse_double(tokens[0], &time_s))
          fail_at(path, line_number, "the time ('" + tokens[0] + "') of a missing sample is not a number");
        check_time(line_number, time_s);
        ++missing_samples_;
        return true;
      });
  if (times_s_.empty()) fail_at(path, 0, "the pose log holds no sample (expected lines 'time,16 matrix values')");
}

double PoseLog::longest_interval_s() const {
  double longest = 0;
  for (std::size_t i = 1; i < times_s_.size(); ++i) longest = std::max(longest, times_s_[i] - times_s_[i - 1]);
  return longest;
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
  // At a sample's own time, the sample as it was read (the quaternion round trip below would move its last bits).
  if (time_s == times_s_[i0]) return poses_[i0];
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
