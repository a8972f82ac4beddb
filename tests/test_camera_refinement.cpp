// The hand-eye and time-offset refinement's algebra: the result applied through eq. 2 gives the cameras the search
// scored, and what a trajectory cannot observe is found from the trajectory alone, against closed-form cases.
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>

#include "c3reg/camera_refinement.h"
#include "c3reg/config.h"
#include "c3reg/gt/pose_file.h"
#include "c3reg/hand_eye.h"
#include "c3reg/pose_log.h"
#include "c3reg/quality/camera_error.h"
#include "c3reg/transform.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

using c3reg::JointParams;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d pose(double a, double b, double g, double x, double y, double z) {
  c3reg::TransformParams p;
  p << a, b, g, x, y, z;
  return c3reg::transform_from_params(p);
}

// A robot log of `robot(t)` sampled at 100 Hz over [0, 10] s.
std::string write_log(const std::string& dir, const std::function<Eigen::Isometry3d(double)>& robot) {
  std::vector<double> times;
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i <= 1000; ++i) {
    times.push_back(i * 0.01);
    poses.push_back(robot(i * 0.01));
  }
  const std::string path = dir + "/pose.txt";
  c3reg::write_pose_log(path, times, poses);
  return path;
}

std::vector<double> keyframe_times() {
  std::vector<double> t;
  for (int k = 0; k < 12; ++k) t.push_back(1.0 + 8.0 * k / 11);
  return t;
}

JointParams half_range() {
  JointParams h;
  h << 0.035, 0.035, 0.035, 3, 3, 3, 0.035, 0.035, 0.035, 3, 3, 3, 0.2;
  return h;
}

}  // namespace

TEST_CASE("camera refinement: X·E, pose_start + dt and G·M give through eq. 2 the cameras the search scored",
          "[refinement]") {
  const std::string dir = c3reg_test::scratch_dir("refine_apply");
  // A robot that turns about two axes while it moves, and a calibration far from every origin.
  const c3reg::PoseLog log(write_log(dir, [](double t) {
    return pose(0.3 * std::sin(t), 0.2 * std::cos(0.7 * t), 0.1 * t, 400 + 5 * t, -200 + 3 * std::sin(t), 150);
  }));
  c3reg::HandEye he;
  he.X = pose(0.4, -0.3, 1.2, 20, -35, 60);
  he.A_cal = pose(-0.2, 0.5, 0.1, 300, 120, -80);
  he.B_cal = pose(1.0, 0.2, -0.7, -150, 250, 90);
  const Eigen::Isometry3d M0 = pose(0.3, -0.2, 0.5, 40, -20, 30);
  const c3reg::CameraTrajectoryModel model(log, he, keyframe_times(), M0, Eigen::Vector3d(10, -5, 250));

  JointParams zero = JointParams::Zero();
  for (std::size_t k = 0; k < model.keyframes(); ++k) {
    const Eigen::Isometry3d expected = M0.inverse() * c3reg::camera_pose_from_robot(he, log.at(keyframe_times()[k]));
    CHECK((model.T_model_camera(zero, k).matrix() - expected.matrix()).norm() < 1e-9);
  }
  JointParams p;
  p << 0.01, -0.02, 0.015, 1.5, -0.7, 2.0, 0.017, -0.01, 0.02, 0.8, -1.2, 0.5, 0.07;
  const auto applied = model.apply(p);
  CHECK((applied.hand_eye.A_cal.matrix() - he.A_cal.matrix()).norm() == 0);
  CHECK((applied.hand_eye.B_cal.matrix() - he.B_cal.matrix()).norm() == 0);
  CHECK(applied.time_offset_s == 0.07);
  for (std::size_t k = 0; k < model.keyframes(); ++k) {
    const Eigen::Isometry3d through_eq2 =
        applied.T_world_model.inverse() *
        c3reg::camera_pose_from_robot(applied.hand_eye, log.at(keyframe_times()[k] + applied.time_offset_s));
    CHECK((model.T_model_camera(p, k).matrix() - through_eq2.matrix()).norm() < 1e-8);
  }
}

TEST_CASE("camera refinement: along a straight lumen at constant speed, roll, the hand-eye translation and the "
          "time offset are not observable, but the tilts are",
          "[refinement]") {
  const std::string dir = c3reg_test::scratch_dir("refine_straight");
  // X = A_cal = B_cal = I: the camera is the robot, moving along its own viewing axis at 6 mm/s.
  const c3reg::PoseLog log(write_log(dir, [](double t) { return pose(0, 0, 0, 0, 0, 6 * t); }));
  const c3reg::CameraTrajectoryModel model(log, c3reg::HandEye{}, keyframe_times(), Eigen::Isometry3d::Identity(),
                                           Eigen::Vector3d(0, 0, 30));
  const Eigen::MatrixXd J = c3reg::camera_pose_jacobian(model, JointParams::Zero(), half_range(), 20);
  const c3reg::Observability o = c3reg::fix_unobservable(J, std::vector<bool>(c3reg::kJointParams, true), 0.1);
  std::vector<int> fixed = o.fixed;
  std::sort(fixed.begin(), fixed.end());
  CHECK(fixed == std::vector<int>{8, 9, 10, 11, 12});  // handeye_gamma, _tx, _ty, _tz, time_offset
  for (int i : fixed) CHECK(o.fraction[i] < 1e-6);
  CHECK(o.fraction[6] > 0.1);
  CHECK(o.fraction[7] > 0.1);
  for (int i = 0; i < 6; ++i) CHECK(o.free[i]);
  CHECK(o.free[6]);
  CHECK(o.free[7]);
  CHECK_FALSE(o.free[12]);
}

TEST_CASE("camera refinement: a trajectory that turns about all three axes at a varying speed observes every parameter",
          "[refinement]") {
  const std::string dir = c3reg_test::scratch_dir("refine_turning");
  const c3reg::PoseLog log(write_log(dir, [](double t) {
    return pose(0.8 * std::sin(0.8 * t), 0.6 * std::cos(0.5 * t), 0.5 * std::sin(0.3 * t), 3 * std::sin(t),
                2 * std::cos(0.6 * t), 6 * t + 4 * std::sin(1.3 * t));
  }));
  const c3reg::CameraTrajectoryModel model(log, c3reg::HandEye{}, keyframe_times(), Eigen::Isometry3d::Identity(),
                                           Eigen::Vector3d(0, 0, 30));
  const Eigen::MatrixXd J = c3reg::camera_pose_jacobian(model, JointParams::Zero(), half_range(), 20);
  const c3reg::Observability o = c3reg::fix_unobservable(J, std::vector<bool>(c3reg::kJointParams, true), 0.1);
  CAPTURE(o.fixed);
  CHECK(o.fixed.empty());
  for (int i = 0; i < c3reg::kJointParams; ++i) {
    INFO(c3reg::joint_param_name(i));
    CHECK(o.fraction[i] > 0.1);
  }
  // Not searching a parameter (registration.refine without it) leaves it out of every other's comparison: what
  // the time offset could take up of the translations along the way is then theirs alone.
  std::vector<bool> no_time(c3reg::kJointParams, true);
  no_time[12] = false;
  const std::vector<double> without = c3reg::observable_fractions(J, no_time);
  CHECK(without[12] == 0);
  bool some_gained = false;
  for (int i = 0; i < 12; ++i) {
    CHECK(without[i] >= o.fraction[i] - 1e-12);
    some_gained = some_gained || without[i] > o.fraction[i] + 1e-3;
  }
  CHECK(some_gained);
}

TEST_CASE("camera pose errors: a known rotation and shift of every frame, and quantiles of the frames",
          "[refinement][quality]") {
  std::vector<Eigen::Isometry3d> truth, result;
  for (int f = 0; f < 5; ++f) {
    const Eigen::Isometry3d T = pose(0.1 * f, 0.2, -0.1 * f, f, 2 * f, 30);
    truth.push_back(T);
    Eigen::Isometry3d off = T;
    off.linear() = T.linear() * Eigen::AngleAxisd((f + 1) * kPi / 180, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    off.translation() += Eigen::Vector3d(0, 0.3 * (f + 1), 0.4 * (f + 1));
    result.push_back(off);
  }
  const c3reg::CameraPoseErrors e = c3reg::camera_pose_errors(truth, result);
  for (int f = 0; f < 5; ++f) {
    CHECK(e.rotation_deg[f] == Approx(f + 1).epsilon(1e-9));
    CHECK(e.translation_mm[f] == Approx(0.5 * (f + 1)).epsilon(1e-9));
  }
  CHECK(c3reg::quantile(e.rotation_deg, 0.5) == Approx(3));
  CHECK(c3reg::quantile(e.rotation_deg, 1.0) == Approx(5));
  CHECK(c3reg::quantile(e.rotation_deg, 0.95) == Approx(4.8));
  CHECK(std::isnan(c3reg::quantile({}, 0.5)));
}

TEST_CASE("synth: --handeye-error puts a calibration error of that size into the config, the truth into gt.yaml",
          "[refinement][synth]") {
  const std::string seq =
      c3reg_test::fixture_sequence_dir("handeye_sequence", " --handeye-error 1,1 --time-offset 0.05");
  const YAML::Node config = YAML::LoadFile(seq + "/config.yaml");
  const YAML::Node gt = YAML::LoadFile(seq + "/gt.yaml");
  const Eigen::Isometry3d X_config =
      c3reg::isometry_from_row_major(config["sequence"]["X"].as<std::vector<double>>(), "config X");
  const Eigen::Isometry3d X_true = c3reg::isometry_from_row_major(gt["hand_eye_X_row_major"].as<std::vector<double>>(), "gt X");
  const Eigen::Isometry3d E = X_true.inverse() * X_config;
  CHECK(Eigen::AngleAxisd(E.linear()).angle() * 180 / kPi == Approx(1).epsilon(1e-9));
  CHECK(E.translation().norm() == Approx(1).epsilon(1e-9));
  const double pose_start_true = gt["pose_start_time_s"].as<double>();
  CHECK(pose_start_true == Approx(config["sequence"]["pose_start_time_s"].as<double>() + 0.05));

  // The truth's cameras are eq. 2 with the true X at the true times: what the refinement must find.
  c3reg::HandEye he;
  he.X = X_true;
  he.A_cal = c3reg::isometry_from_row_major(config["sequence"]["A_cal"].as<std::vector<double>>(), "A_cal");
  he.B_cal = c3reg::isometry_from_row_major(config["sequence"]["B_cal"].as<std::vector<double>>(), "B_cal");
  const c3reg::PoseLog log(seq + "/pose.txt");
  const YAML::Node poses = gt["camera_poses_T_world_camera_row_major"];
  const double fps = config["sequence"]["frame_rate_hz"].as<double>();
  double worst_mm = 0, worst_config_mm = 0;
  c3reg::HandEye he_config = he;
  he_config.X = X_config;
  for (std::size_t f = 0; f < poses.size(); ++f) {
    const Eigen::Isometry3d truth = c3reg::isometry_from_row_major(poses[f].as<std::vector<double>>(), "gt pose");
    const Eigen::Isometry3d A = log.at(pose_start_true + static_cast<double>(f) / fps);
    worst_mm = std::max(worst_mm, (c3reg::camera_pose_from_robot(he, A).translation() - truth.translation()).norm());
    worst_config_mm = std::max(
        worst_config_mm, (c3reg::camera_pose_from_robot(he_config, A).translation() - truth.translation()).norm());
  }
  // The log interpolates its 63 Hz samples; the config's X puts the cameras off by the error's size and more.
  CHECK(worst_mm < 0.01);
  CHECK(worst_config_mm > 0.5);
}

TEST_CASE("register: refine=model+handeye+time_offset reports the refined X and offset with their σ, evaluate and "
          "rendergt use them",
          "[refinement][end-to-end]") {
  const std::string seq =
      c3reg_test::fixture_sequence_dir("handeye_sequence", " --handeye-error 1,1 --time-offset 0.05");
  c3reg_test::TempDir out("refine_e2e");
  const std::string common = "register " + seq + "/config.yaml --quiet --set keyframes.K=3"
                             " --set registration.scales=[0.25] --set registration.refine=model+handeye+time_offset"
                             " --set registration.refine_keyframes=6"
                             " --set 'optimizer=[{plugin: cmaes, population: 16, max_generations: 40, tol_sigma: 1e-4}]'";
  auto reg = c3reg_test::run_c3reg(common + " --out " + out / "r");
  INFO(reg.output);
  REQUIRE(reg.exit_code == 0);
  CHECK(reg.output.find("refinement: 6 keyframes from frame 0 to 29") != std::string::npos);
  const YAML::Node result = YAML::LoadFile(out / "r/result.yaml");
  const YAML::Node r = result["refinement"];
  REQUIRE(r);
  CHECK(r["keyframes"].size() == 6);
  CHECK(r["loss_after"].as<double>() <= r["loss_before"].as<double>());
  // Its σ used the edge error the model-only uncertainty used, and says where that came from.
  REQUIRE(result["uncertainty"]["edge_error_px"]);
  CHECK(r["edge_error_px"].as<double>() == result["uncertainty"]["edge_error_px"].as<double>());
  CHECK(r["edge_error_from"].as<std::string>() == result["uncertainty"]["edge_error_from"].as<std::string>());
  // One second of travel along the lumen: some of X cannot be seen, and what can be has a finite σ.
  int searched = 0;
  for (int i = 0; i < c3reg::kJointParams; ++i) {
    const YAML::Node p = r["parameters"][c3reg::joint_param_name(i)];
    REQUIRE(p);
    const double fraction = p["observable_fraction"].as<double>();
    CHECK(fraction >= 0);
    CHECK(fraction <= 1 + 1e-9);
    if (!p["searched"].as<bool>()) {
      CHECK(p["change"].as<double>() == 0);
      continue;
    }
    ++searched;
    CHECK(p["sigma"].as<double>() > 0);
    CHECK(std::abs(p["change"].as<double>()) <= p["bound"].as<double>() + 1e-12);
  }
  CHECK(searched >= 6);  // the model at least
  CHECK(searched + static_cast<int>(r["not_observable"].size()) == c3reg::kJointParams);
  const double pose_start = YAML::LoadFile(seq + "/config.yaml")["sequence"]["pose_start_time_s"].as<double>();
  CHECK(r["pose_start_time_s"].as<double>() == Approx(pose_start + r["time_offset_change_s"].as<double>()));

  auto eval = c3reg_test::run_c3reg("evaluate " + out / "r/result.yaml --gt " + seq + "/gt.yaml");
  INFO(eval.output);
  REQUIRE(eval.exit_code == 0);
  CHECK(c3reg_test::output_field(eval.output, "camera_translation_error_median_mm") >= 0);
  CHECK(c3reg_test::output_field(eval.output, "camera_rotation_error_max_deg") >=
        c3reg_test::output_field(eval.output, "camera_rotation_error_median_deg"));
  const double gt_start = YAML::LoadFile(seq + "/gt.yaml")["pose_start_time_s"].as<double>();
  CHECK(c3reg_test::output_field(eval.output, "time_offset_error_s") ==
        Approx(r["pose_start_time_s"].as<double>() - gt_start).margin(1e-5));
  c3reg_test::output_field(eval.output, "hand_eye_rotation_error_deg");

  // rendergt renders with the refined calibration: its record says so and keeps it, so a resume cannot mix two.
  auto gt = c3reg_test::run_c3reg("rendergt " + seq + "/config.yaml --transform " + out / "r/result.yaml --out " +
                                  out / "gt --quiet");
  INFO(gt.output);
  REQUIRE(gt.exit_code == 0);
  const YAML::Node record = YAML::LoadFile(out / "gt/rendergt.yaml");
  CHECK(record["transform_source"].as<std::string>().find("refined hand-eye X") != std::string::npos);
  CHECK(record["settings"]["refined_pose_start_time_s"].as<double>() == Approx(r["pose_start_time_s"].as<double>()));
  // The ground truth's cameras are the ones evaluate judges: final_transform with the refined X and offset, and
  // not the config's (which differ by the calibration change G and the time shift).
  const std::vector<Eigen::Isometry3d> rendered = c3reg::gt::read_c3vd_pose_file(out / "gt/pose.txt");
  const std::vector<Eigen::Isometry3d> judged = c3reg::result_camera_poses(result, out / "r/result.yaml", 30);
  YAML::Node unrefined = YAML::Clone(result);
  unrefined.remove("refinement");
  const std::vector<Eigen::Isometry3d> config_cameras = c3reg::result_camera_poses(unrefined, out / "r/result.yaml", 30);
  REQUIRE(rendered.size() == 30);
  double worst = 0, config_worst = 0;
  for (int f = 0; f < 30; ++f) {
    worst = std::max(worst, (rendered[f].matrix() - judged[f].matrix()).cwiseAbs().maxCoeff());
    config_worst = std::max(config_worst, (rendered[f].matrix() - config_cameras[f].matrix()).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-3);
  CHECK(config_worst > 1e-2);
}
