// Hand-eye calibration (AX = XB): recovery of a known X from synthetic pairs with and without noise, equation 2
// reproducing the camera poses with the output, the pairs file's errors, degenerate motions and the CLI's YAML.
#include <catch2/catch.hpp>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/plugin.h"
#include "c3reg/recording/hand_eye_calibration.h"
#include "c3reg/recording/hand_eye_pairs.h"
#include "c3reg/run_config.h"
#include "c3reg/transform.h"
#include "test_helpers.h"

using Catch::Matchers::Contains;
using c3reg_test::TempDir;

namespace {

c3reg::HandEyeSynth synth(int count, uint64_t seed, double noise_deg, double noise_mm) {
  c3reg::HandEyeSynthSettings s;
  s.count = count;
  s.seed = seed;
  s.noise_rotation_deg = noise_deg;
  s.noise_translation_mm = noise_mm;
  return c3reg::synthesize_hand_eye_pairs(s);
}

using c3reg_test::error_of;

// A pair line from A, B (column-major each), for hand-written files.
std::string pair_line(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  std::string line;
  for (const Eigen::Isometry3d* T : {&A, &B})
    for (double v : c3reg::matrix_column_major(*T)) line += (line.empty() ? "" : " ") + c3reg::number_text(v, 17);
  return line;
}

}  // namespace

TEST_CASE("hand-eye: noise-free pairs give X exactly, and equation 2 reproduces every B_i", "[handeye]") {
  const c3reg::HandEyeSynth s = synth(10, 3, 0, 0);
  const c3reg::HandEyeCalibration c = c3reg::calibrate_hand_eye(s.pairs, {}, "synthetic");
  REQUIRE(c.motions.size() == 45);
  for (const c3reg::HandEyeSolution* solution : {&c.park_martin, &c.refined}) {
    const c3reg::PoseResidual error = c3reg::pose_residual(s.X, solution->hand_eye.X);
    CHECK(error.rotation_deg < 1e-8);
    CHECK(error.translation_mm < 1e-8);
    CHECK(solution->motion_stats.max_deg < 1e-8);
    CHECK(solution->motion_stats.max_mm < 1e-8);
    CHECK(solution->T_target_base.matrix().isApprox(s.T_target_base.matrix(), 1e-10));
  }
  // The output plugged into c3reg's equation 2 (c3reg/hand_eye.h) gives back the input camera poses.
  for (const auto& p : s.pairs) {
    const Eigen::Isometry3d B = c3reg::camera_pose_from_robot(c.refined.hand_eye, p.A);
    CHECK((B.matrix() - p.B.matrix()).cwiseAbs().maxCoeff() < 1e-9);
  }
  CHECK(c.refined.hand_eye.A_cal.isApprox(s.pairs[0].A, 1e-15));
}

TEST_CASE("hand-eye: noisy pairs give X within the noise, and the refinement fits better than Park & Martin",
          "[handeye]") {
  // 0.1° and 0.2 mm per axis on B, 18 pairs. Over seeds 1-200 the refined X was off by at most 0.164° and 0.50 mm
  // (median 0.071°, 0.21 mm; Park & Martin's: at most 0.27° and 0.47 mm); the bounds are about twice those maxima.
  for (uint64_t seed : {1, 2, 3}) {
    const c3reg::HandEyeSynth s = synth(18, seed, 0.1, 0.2);
    const c3reg::HandEyeCalibration c = c3reg::calibrate_hand_eye(s.pairs, {}, "synthetic");
    const c3reg::PoseResidual error = c3reg::pose_residual(s.X, c.refined.hand_eye.X);
    INFO("seed " << seed << ": X off by " << error.rotation_deg << " deg, " << error.translation_mm << " mm");
    CHECK(error.rotation_deg < 0.3);
    CHECK(error.translation_mm < 1.0);
    // Ceres starts at Park & Martin and only accepts steps that lower the cost. The weighted cost trades a little
    // rotation residual for translation: the AX = XB translation RMS fell on all 200 seeds, the rotation RMS may rise.
    CHECK(c.refined.cost <= c.park_martin.cost);
    CHECK(c.refined.motion_stats.rms_mm <= c.park_martin.motion_stats.rms_mm * 1.001);
    // Equation 2 predicts each B_i to within the noise: per-axis σ 0.1°/0.2 mm make errors of ~0.16°/0.32 mm
    // (RMS over a seed's pairs at most 0.22° and 0.41 mm over 200 seeds).
    CHECK(c.refined.pose_stats.rms_deg < 0.4);
    CHECK(c.refined.pose_stats.rms_mm < 0.8);
    for (std::size_t i = 0; i < s.pairs.size(); ++i) {
      const c3reg::PoseResidual r =
          c3reg::pose_residual(s.pairs[i].B, c3reg::camera_pose_from_robot(c.refined.hand_eye, s.pairs[i].A));
      CHECK(r.rotation_deg == Approx(c.refined.pose_residuals[i].rotation_deg).margin(1e-12));
      CHECK(r.rotation_deg < 0.6);
      CHECK(r.translation_mm < 1.5);
    }
  }
}

TEST_CASE("hand-eye: pairs files round-trip, bad lines are refused with FILE:LINE", "[handeye]") {
  TempDir dir("handeye_parse");
  const c3reg::HandEyeSynth s = synth(4, 5, 0, 0);
  const std::string good = dir / "pairs.txt";
  c3reg::write_hand_eye_pairs(good, s.pairs, {"a comment"});
  std::vector<c3reg::HandEyePair> read = c3reg::read_hand_eye_pairs(good);
  REQUIRE(read.size() == 4);
  for (std::size_t i = 0; i < read.size(); ++i) {
    CHECK(read[i].A.isApprox(s.pairs[i].A, 1e-14));
    CHECK(read[i].B.isApprox(s.pairs[i].B, 1e-14));
    CHECK(read[i].line == static_cast<int>(i) + 2);  // after the comment line
  }

  // Whitespace-separated, with blank and comment lines.
  const std::string spaced = dir / "spaced.txt";
  c3reg_test::write_file(spaced, "# A then B\n\n" + pair_line(s.pairs[0].A, s.pairs[0].B) + "\n\n" +
                                     pair_line(s.pairs[1].A, s.pairs[1].B) + "\n");
  read = c3reg::read_hand_eye_pairs(spaced);
  REQUIRE(read.size() == 2);
  CHECK(read[1].line == 5);
  CHECK(read[1].B.isApprox(s.pairs[1].B, 1e-14));

  const std::string short_line = dir / "short.txt";
  c3reg_test::write_file(short_line, pair_line(s.pairs[0].A, s.pairs[0].B) + "\n\n1 2 3\n");
  CHECK(error_of([&] { c3reg::read_hand_eye_pairs(short_line); }) ==
        short_line + ":3: expected 32 values (A = T_base_ee then B = T_target_cam, 16 values column-major each), found 3");

  const std::string word = dir / "word.txt";
  c3reg_test::write_file(word, pair_line(s.pairs[0].A, s.pairs[0].B) + " x\n");
  CHECK_THAT(error_of([&] { c3reg::read_hand_eye_pairs(word); }), Contains(word + ":1: expected 32 values"));

  const std::string non_number = dir / "nan.txt";
  std::string line = pair_line(s.pairs[0].A, s.pairs[0].B);
  line.replace(0, line.find(' '), "one");
  c3reg_test::write_file(non_number, line + "\n");
  CHECK_THAT(error_of([&] { c3reg::read_hand_eye_pairs(non_number); }),
             Contains(non_number + ":1: value 1 of 32 ('one') is not a number"));

  // B scaled by 2: not a rotation.
  const std::string scaled = dir / "scaled.txt";
  Eigen::Isometry3d B2 = s.pairs[1].B;
  B2.linear() *= 2;
  c3reg_test::write_file(scaled, "# ok, then a bad B\n" + pair_line(s.pairs[0].A, s.pairs[0].B) + "\n" +
                                     pair_line(s.pairs[1].A, B2) + "\n");
  CHECK_THAT(error_of([&] { c3reg::read_hand_eye_pairs(scaled); }),
             Contains(scaled + ":3: B (camera pose, values 17-32): not a rigid transform"));

  CHECK_THAT(error_of([&] { c3reg::read_hand_eye_pairs(dir / "missing.txt"); }), Contains(dir / "missing.txt"));
}

TEST_CASE("hand-eye: too few pairs and degenerate motions are refused, naming the file", "[handeye]") {
  const c3reg::HandEyeSynth s = synth(6, 7, 0, 0);
  const std::vector<c3reg::HandEyePair> two(s.pairs.begin(), s.pairs.begin() + 2);
  CHECK(error_of([&] { c3reg::calibrate_hand_eye(two, {}, "pairs.txt"); }) ==
        "pairs.txt: only 2 pose pair(s); hand-eye calibration needs at least 3 (two relative motions about "
        "non-parallel axes)");

  // Every pose turned about the end-effector's own z axis (and moved): X's rotation about z is not observable.
  std::vector<c3reg::HandEyePair> single_axis, translation_only;
  for (int i = 0; i < 6; ++i) {
    c3reg::HandEyePair p;
    p.A = Eigen::Translation3d(400 + 10 * i, 20 * i % 30, 300 - 7 * i) *
          Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()) * Eigen::AngleAxisd(0.2 * i, Eigen::Vector3d::UnitZ());
    p.B = s.T_target_base * p.A * s.X;
    single_axis.push_back(p);
    p.A.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
    p.B = s.T_target_base * p.A * s.X;
    translation_only.push_back(p);
  }
  CHECK_THAT(error_of([&] { c3reg::calibrate_hand_eye(single_axis, {}, "pairs.txt"); }),
             Contains("pairs.txt: degenerate motions: every relative rotation of the robot is about one axis") &&
                 Contains("axis [0.000 0.000 1.000]") && Contains("at least two non-parallel axes"));
  CHECK_THAT(error_of([&] { c3reg::calibrate_hand_eye(translation_only, {}, "pairs.txt"); }),
             Contains("pairs.txt: the robot poses hardly rotate (largest rotation between two poses "));
  // One pose turned about another axis is enough.
  single_axis[5].A = single_axis[5].A * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX());
  single_axis[5].B = s.T_target_base * single_axis[5].A * s.X;
  const c3reg::HandEyeCalibration c = c3reg::calibrate_hand_eye(single_axis, {}, "pairs.txt");
  CHECK(c3reg::pose_residual(s.X, c.refined.hand_eye.X).rotation_deg < 1e-6);
}

TEST_CASE("hand-eye CLI: synthetic pairs in, a sequence block out that c3reg's config accepts", "[handeye]") {
  TempDir dir("handeye_cli");
  const std::string pairs = dir / "pairs.txt";
  auto r = c3reg_test::run_c3reg("calibrate synth-pairs --out " + pairs + " --seed 4 --count 12 --noise-deg 0.05 --noise-mm 0.1");
  REQUIRE(r.exit_code == 0);
  r = c3reg_test::run_c3reg("calibrate handeye " + pairs + " --rotation-weight 50");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("AX = XB, 66 motions  Park & Martin:") && Contains("refined:") &&
                           Contains("equation 2, 12 poses") && Contains("wrote " + (dir / "handeye.yaml")));
  CHECK_THAT(r.output, !Contains("warning"));

  // The written file, loaded as a sequence config, carries the solution.
  c3reg::Registry registry;
  c3reg::load_plugins(&registry, {});
  const c3reg::RunConfig run = c3reg::resolve_run_config(c3reg::Config::load(dir / "handeye.yaml", {}), registry);
  c3reg::HandEyeSynthSettings settings;
  settings.count = 12;
  settings.seed = 4;
  settings.noise_rotation_deg = 0.05;
  settings.noise_translation_mm = 0.1;
  const c3reg::HandEyeSynth truth = c3reg::synthesize_hand_eye_pairs(settings);
  const c3reg::HandEyeCalibration c = c3reg::calibrate_hand_eye(truth.pairs, [] {
    c3reg::HandEyeOptions o;
    o.rotation_weight_mm_per_rad = 50;
    return o;
  }(), pairs);
  CHECK(run.sequence.hand_eye.X.isApprox(c.refined.hand_eye.X, 1e-12));
  CHECK(run.sequence.hand_eye.A_cal.isApprox(c.refined.hand_eye.A_cal, 1e-12));
  CHECK(run.sequence.hand_eye.B_cal.isApprox(c.refined.hand_eye.B_cal, 1e-12));
  CHECK(c3reg::pose_residual(truth.X, run.sequence.hand_eye.X).rotation_deg < 0.1);

  // An existing output is kept unless --overwrite.
  r = c3reg_test::run_c3reg("calibrate handeye " + pairs);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir / "handeye.yaml") && Contains("--overwrite"));
  r = c3reg_test::run_c3reg("calibrate handeye " + pairs + " --overwrite --no-per-pair --out " + (dir / "other.yaml"));
  CHECK(r.exit_code == 0);
  CHECK(c3reg::path_exists(dir / "other.yaml"));

  // B given as solvePnP's T_cam_target (not inverted): AX = XB cannot fit, and the CLI says what to check.
  std::vector<c3reg::HandEyePair> inverted = truth.pairs;
  for (auto& p : inverted) p.B = p.B.inverse();
  c3reg::write_hand_eye_pairs(dir / "inverted.txt", inverted, {});
  r = c3reg_test::run_c3reg("calibrate handeye " + (dir / "inverted.txt") + " --out " + (dir / "inv.yaml"));
  CHECK_THAT(r.output, Contains("warning: AX = XB does not fit") && Contains("fits with every B inverted") &&
                           Contains("inverse of solvePnP"));

  // A bad file: exit 1, FILE:LINE, and no output.
  c3reg_test::write_file(dir / "bad.txt", "1 2 3\n");
  r = c3reg_test::run_c3reg("calibrate handeye " + (dir / "bad.txt") + " --out " + (dir / "bad.yaml"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(dir / "bad.txt" + ":1: expected 32 values"));
  CHECK(!c3reg::path_exists(dir / "bad.yaml"));
}
