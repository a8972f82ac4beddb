// Robot pose logs: the column-major format, every broken line refused with its line number, slerp between
// samples, the covered time range, and the write/read round trip.
#include <catch2/catch.hpp>

#include "test_helpers.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <unistd.h>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/pose_log.h"
#include "c3reg/transform.h"

using c3reg::PoseLog;
using Catch::Matchers::Contains;

namespace {

const double kPi = 3.14159265358979323846;

std::string temp_dir() { return c3reg_test::scratch_dir("pose_log"); }

std::string write_text(const std::string& text) {
  const std::string path = temp_dir() + "/pose.txt";
  std::ofstream(path) << text;
  return path;
}

// One log line: time then the column-major entries of T.
std::string line_of(double time_s, const Eigen::Isometry3d& T) {
  std::string line = c3reg::number_text(time_s, 17);
  for (double v : c3reg::matrix_column_major(T)) line += "," + c3reg::number_text(v, 17);
  return line + "\n";
}

Eigen::Isometry3d rz_deg(double deg, const Eigen::Vector3d& t = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(deg * kPi / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = t;
  return T;
}

const char* kIdentity16 = "1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1";

// A good first sample, a comment, then `bad` on line 3.
std::string with_bad_line_3(const std::string& bad) {
  return std::string("0,") + kIdentity16 + "\n# comment\n" + bad + "\n";
}

}  // namespace

TEST_CASE("pose log: commas or whitespace, comments and blank lines skipped", "[pose_log]") {
  const std::string path = write_text("# time, 16 values column-major\n\n0," + std::string(kIdentity16) +
                                      "\n0.5  1 0 0 0  0 1 0 0  0 0 1 0  1 2 3 1\r\n");
  const PoseLog log(path);
  REQUIRE(log.times_s().size() == 2);
  CHECK(log.first_time_s() == 0.0);
  CHECK(log.last_time_s() == 0.5);
  CHECK(log.poses()[1].translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

TEST_CASE("pose log: column-major, translation is values 13-15 of the 16", "[pose_log]") {
  // Rz(90°) maps x to y: its first column (values 1-4) is (0, 1, 0, 0).
  const PoseLog log(write_text("2.0, 0,1,0,0, -1,0,0,0, 0,0,1,0, 10,20,30,1\n"));
  const Eigen::Isometry3d A = log.at(2.0);
  CHECK(A.translation().isApprox(Eigen::Vector3d(10, 20, 30)));
  CHECK((A.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
}

TEST_CASE("pose log: each broken line is refused with its line number", "[pose_log]") {
  struct Case {
    const char* line;
    const char* message;
  };
  const Case cases[] = {
      {"1, 1,0,0,0, 0,1,0,0, 0,0,1", "expected 17 values (time + 16 matrix entries, or time,missing), found 12"},
      {"1, 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1, 7", "found 18"},
      {"1, 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,abc,0,1", "value 15 of 17 ('abc') is not a number"},
      {"1, 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,,0,1", "value 15 of 17 ('') is not a number"},
      {"0, 1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1", "timestamps must increase"},
      {"1, 1.1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1", "not orthonormal"},
      {"1, -1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1", "det(R)"},
      {"1, 1,0,0,1, 0,1,0,0, 0,0,1,0, 0,0,0,1", "bottom row is 1 0 0 1, expected 0 0 0 1"},
  };
  for (const Case& c : cases) {
    INFO(c.line);
    const std::string path = write_text(with_bad_line_3(c.line));
    REQUIRE_THROWS_WITH(PoseLog(path), Contains(path + ":3: ") && Contains(c.message));
  }
}

TEST_CASE("pose log: missing file and empty log are refused naming the file", "[pose_log]") {
  const std::string missing = temp_dir() + "/no_such_pose.txt";
  REQUIRE_THROWS_WITH(PoseLog(missing), Contains(missing) && Contains("cannot open"));
  const std::string empty = write_text("# only a comment\n\n");
  REQUIRE_THROWS_WITH(PoseLog(empty), Contains(empty) && Contains("no sample"));
}

TEST_CASE("pose log: slerp and linear translation between samples", "[pose_log]") {
  const Eigen::Isometry3d A0 = rz_deg(0), A1 = rz_deg(90, Eigen::Vector3d(10, -4, 2));
  const PoseLog log(write_text(line_of(0, A0) + line_of(2, A1)));

  CHECK(log.at(0).isApprox(A0, 1e-12));
  CHECK(log.at(2).isApprox(A1, 1e-12));

  const Eigen::Isometry3d mid = log.at(1);
  const Eigen::AngleAxisd rotation(mid.linear());
  CHECK(rotation.angle() * 180 / kPi == Approx(45).margin(1e-9));
  CHECK(rotation.axis().isApprox(Eigen::Vector3d::UnitZ()));
  CHECK(mid.translation().isApprox(Eigen::Vector3d(5, -2, 1)));

  const Eigen::AngleAxisd quarter(log.at(0.5).linear());
  CHECK(quarter.angle() * 180 / kPi == Approx(22.5).margin(1e-9));
}

TEST_CASE("pose log: a time outside the covered range is refused", "[pose_log]") {
  const std::string path = write_text(line_of(1, rz_deg(0)) + line_of(3, rz_deg(10)));
  const PoseLog log(path);
  REQUIRE_THROWS_WITH(log.at(0.5), Contains(path) && Contains("time 0.5 s") && Contains("[1, 3] s"));
  REQUIRE_THROWS_WITH(log.at(3.25), Contains(path) && Contains("time 3.25 s"));
  REQUIRE_THROWS_AS(log.at(std::nan("")), c3reg::Error);
}

TEST_CASE("pose log: write then read gives back the same samples", "[pose_log]") {
  std::vector<double> times_s;
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < 5; ++i) {
    times_s.push_back(0.1 * i + 1.0 / 3.0);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(Eigen::Vector4d::Random().normalized()).toRotationMatrix();
    T.translation() = Eigen::Vector3d::Random() * 100;
    poses.push_back(T);
  }
  const std::string path = temp_dir() + "/written.txt";
  c3reg::write_pose_log(path, times_s, poses);
  const PoseLog log(path);
  REQUIRE(log.times_s() == times_s);  // %.17g round-trips doubles exactly
  for (std::size_t i = 0; i < poses.size(); ++i) CHECK(log.poses()[i].isApprox(poses[i], 1e-14));

  std::vector<double> backwards = times_s;
  std::swap(backwards[1], backwards[2]);
  REQUIRE_THROWS_WITH(c3reg::write_pose_log(path, backwards, poses), Contains(path) && Contains("do not increase"));
}

TEST_CASE("pose log: an EM tracker's 40 Hz log with gaps is interpolated across them", "[pose_log]") {
  // Truth: rotation about z at 20 deg/s and translation at (4, -2, 1) mm/s, sampled at 40 Hz. Samples 10-17 are lost
  // ("missing" or 16 nan, as trackers write), a gap of 0.225 s.
  auto truth = [](double t) { return rz_deg(20 * t, Eigen::Vector3d(4, -2, 1) * t); };
  std::string text = "# EM sensor, 40 Hz\n";
  for (int i = 0; i <= 40; ++i) {
    const double t = i / 40.0;
    if (i >= 10 && i <= 13) text += std::to_string(t) + ",MISSING\n";
    else if (i >= 14 && i <= 17) text += std::to_string(t) + ", nan,nan,nan,nan, nan,nan,nan,nan, nan,nan,nan,nan, NaN,NaN,NaN,NaN\n";
    else text += line_of(t, truth(t));
  }
  const PoseLog log(write_text(text));
  CHECK(log.missing_samples() == 8);
  CHECK(log.times_s().size() == 33);
  CHECK(log.longest_interval_s() == Approx(0.225));
  // Inside the gap the pose is the slerp / linear blend of the samples at 0.225 s and 0.45 s; the truth's constant
  // rates make that exact.
  for (double t : {0.25, 0.3125, 0.4}) {
    INFO(t);
    CHECK(log.at(t).isApprox(truth(t), 1e-9));
  }
}

TEST_CASE("pose log: a missing sample must still be in time order", "[pose_log]") {
  const std::string path = write_text(line_of(1, rz_deg(0)) + "2,missing\n1.5,missing\n" + line_of(3, rz_deg(10)));
  REQUIRE_THROWS_WITH(PoseLog(path), Contains(path + ":3: ") && Contains("not after the previous sample's 2 s"));
  const std::string bad_time = write_text(line_of(1, rz_deg(0)) + "later,missing\n");
  REQUIRE_THROWS_WITH(PoseLog(bad_time), Contains(bad_time + ":2: ") && Contains("('later') of a missing sample"));
}

TEST_CASE("pose log: between samples ours interpolates, where the authors' PoseLog returned the next sample", "[pose_log]") {
  // Two samples 1/63 s apart (the robot's rate), 6 mm and 3 degrees apart. A frame at a third of the interval
  // is 2 mm and 1 degree from the first sample; the next sample would put it 4 mm and 2 degrees off.
  const Eigen::Isometry3d A0 = rz_deg(0), A1 = rz_deg(3, Eigen::Vector3d(6, 0, 0));
  const double dt = 1.0 / 63;
  const PoseLog log(write_text(line_of(10, A0) + line_of(10 + dt, A1)));
  const Eigen::Isometry3d at = log.at(10 + dt / 3);
  CHECK(at.translation().isApprox(Eigen::Vector3d(2, 0, 0), 1e-6));
  CHECK(Eigen::AngleAxisd(at.linear()).angle() * 180 / kPi == Approx(1).margin(1e-6));
  const Eigen::Isometry3d next_sample = A1;
  CHECK((next_sample.translation() - at.translation()).norm() == Approx(4).margin(1e-6));
}

TEST_CASE("pose log: a row-major log is read with pose_log_order row_major, and read column-major says so", "[pose_log]") {
  const Eigen::Isometry3d A = rz_deg(30, Eigen::Vector3d(5, 6, 7));
  std::string row_line = "0.5";
  for (double v : c3reg::matrix_row_major(A)) row_line += " " + c3reg::number_text(v, 17);
  const std::string path = write_text("# written for the authors' PoseLog.cpp\n" + row_line + "\n");
  const PoseLog log(path, c3reg::PoseMatrixOrder::RowMajor);
  CHECK(log.at(0.5).isApprox(A, 1e-14));
  REQUIRE_THROWS_WITH(PoseLog(path), Contains(path + ":2: ") && Contains("bottom row is 5 6 7 1") &&
                                         Contains("set sequence.pose_log_order: row_major"));
  // A matrix rigid in neither order gets no such hint.
  const std::string broken = write_text(with_bad_line_3("1, 1.1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1"));
  REQUIRE_THROWS_WITH(PoseLog(broken, c3reg::PoseMatrixOrder::RowMajor),
                      Contains("not orthonormal") && !Contains("pose_log_order"));
}

TEST_CASE("pose log: lines of only 16 values are one pose a frame, at the frame rate given", "[pose_log]") {
  // C3VDv3's PoseLog.cpp reads such a log: line n is frame n, at n / 29.97 s.
  std::string text = "# three frames, no times\n";
  for (int n = 0; n < 3; ++n) {
    std::string line;
    for (double v : c3reg::matrix_column_major(rz_deg(10.0 * n, Eigen::Vector3d(n, 0, 0))))
      line += (line.empty() ? "" : ",") + c3reg::number_text(v, 17);
    text += line + "\n";
  }
  const std::string path = write_text(text);
  const PoseLog log(path, c3reg::PoseMatrixOrder::ColumnMajor, 29.97);
  REQUIRE(log.times_s().size() == 3);
  CHECK(log.times_s()[2] == 2 / 29.97);
  CHECK(log.at(1 / 29.97).isApprox(rz_deg(10, Eigen::Vector3d(1, 0, 0)), 1e-12));
  CHECK(log.at(1.5 / 29.97).translation().x() == Approx(1.5));
  // Without a frame rate such a line is an error, as before.
  CHECK_THROWS_WITH(PoseLog(path), Contains("pose.txt:2") && Contains("expected 17 values"));
  // A log that mixes the two kinds names a line of each.
  const std::string mixed = write_text(line_of(0, rz_deg(0)) + kIdentity16 + "\n");
  CHECK_THROWS_WITH(PoseLog(mixed, c3reg::PoseMatrixOrder::ColumnMajor, 30),
                    Contains("pose.txt:2") && Contains("with a time (line 1)") && Contains("without one (line 2)"));
  const std::string bad = write_text(std::string(kIdentity16) + "\n1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,x\n");
  CHECK_THROWS_WITH(PoseLog(bad, c3reg::PoseMatrixOrder::ColumnMajor, 30),
                    Contains("pose.txt:2") && Contains("value 16 of 16 ('x') is not a number"));
}

TEST_CASE("pose log: at a sample's own time the pose is the sample as read, to the last bit", "[pose_log]") {
  // The slerp path turns the matrix into a quaternion and back, which moves its last bits; a sample's own time
  // must not take it (a world-input log's camera is then exactly the file's).
  const Eigen::Isometry3d T1 = rz_deg(37.123456789, Eigen::Vector3d(1.5, -2.25, 3.125)) *
                               Eigen::Isometry3d(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const std::string path = write_text(line_of(0, rz_deg(0)) + line_of(0.5, T1) + line_of(1, rz_deg(60)));
  const PoseLog log(path);
  CHECK(log.at(0.5).matrix() == log.poses()[1].matrix());
  CHECK(log.poses()[1].matrix().isApprox(T1.matrix(), 1e-15));
  // A missing sample is a timed line: it does not mix with untimed ones.
  const std::string mixed = write_text(std::string("0.5,missing\n") + kIdentity16 + "\n");
  CHECK_THROWS_WITH(PoseLog(mixed, c3reg::PoseMatrixOrder::ColumnMajor, 30),
                    Contains("pose.txt:2") && Contains("with a time (line 1)"));
}
