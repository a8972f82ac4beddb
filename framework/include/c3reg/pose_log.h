// The robot pose log of the authors' code: one sample a line, `time,m00,m10,m20,m30,m01,...,m33` — time in
// seconds, then the 16 entries of the end-effector pose A (homogeneous 4x4, mm) in COLUMN-major order, so values
// 13-15 of the 16 are the translation. Commas or whitespace separate; blank lines and lines starting with '#'
// are skipped. The log is sampled at keyframe times by interpolation.
//
// A line of only the 16 matrix values (C3VDv3's PoseLog.cpp reads those too) is at log time n / frame_rate_hz for
// line n (from 0, counting pose lines only), when the log is read with a frame rate: with pose_start_time_s 0,
// line n is video frame n. One log is all timed (missing samples included) or all untimed; an untimed log has no
// way to mark a gap.
//
// A tracker that lost the sensor (an EM tracker in the paper's screening videos) writes the sample's time with
// `missing` (`time,missing`, any case) or 16 `nan`s instead of the matrix. Such a sample is a gap: the poses on
// either side are interpolated across it, as the paper does, and the gaps are counted.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace c3reg {

// The order of a line's 16 matrix values. Column-major is the format above (the authors' README); the authors'
// PoseLog.cpp reads the values row by row, so a log written for their code may be row-major.
enum class PoseMatrixOrder { ColumnMajor, RowMajor };

class PoseLog {
 public:
  // Reads and checks the whole file. Throws Error "FILE:LINE: ..." on a line with the wrong number of values, a
  // non-number, a timestamp not after the previous one or a non-rigid matrix; "FILE: ..." when the file is
  // missing, unreadable or holds no sample. A matrix that is not rigid in `order` but is in the other order says so.
  // untimed_frame_rate_hz > 0 takes lines of 16 values at that rate (0: such a line is an error).
  explicit PoseLog(const std::string& path, PoseMatrixOrder order = PoseMatrixOrder::ColumnMajor,
                   double untimed_frame_rate_hz = 0);

  // Pose at time_s: translation linear and rotation slerped between the neighbouring samples. A time outside
  // [first_time_s(), last_time_s()] throws Error naming the file, the time and the covered range.
  Eigen::Isometry3d at(double time_s) const;

  double first_time_s() const { return times_s_.front(); }
  double last_time_s() const { return times_s_.back(); }
  const std::vector<double>& times_s() const { return times_s_; }
  const std::vector<Eigen::Isometry3d>& poses() const { return poses_; }
  const std::string& path() const { return path_; }
  int missing_samples() const { return missing_samples_; }
  // Longest time between two consecutive samples that have a pose (0 for a log of one sample).
  double longest_interval_s() const;

 private:
  std::string path_;
  std::vector<double> times_s_;  // strictly increasing
  std::vector<Eigen::Isometry3d> poses_;
  int missing_samples_ = 0;
};

// Writes the same format (%.17g, so a read gives back the same numbers) to a temporary file renamed into place.
// Throws Error naming the file when the sizes differ, the list is empty, times do not increase or writing fails.
void write_pose_log(const std::string& path, const std::vector<double>& times_s,
                    const std::vector<Eigen::Isometry3d>& poses);

}  // namespace c3reg
