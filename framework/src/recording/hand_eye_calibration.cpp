// Hand-eye calibration: Park & Martin through OpenCV, a Ceres refinement of X over every relative motion, and the
// fit of W = T_target_base that turns X into equation 2's A_cal/B_cal (frames in hand_eye_calibration.h).
#include "c3reg/recording/hand_eye_calibration.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "c3reg/error.h"

namespace c3reg {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

double rotation_angle_rad(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

template <typename T>
Eigen::Matrix<T, 3, 3> rotation_from_angle_axis(const T* angle_axis) {
  Eigen::Matrix<T, 3, 3> R;
  ceres::AngleAxisToRotationMatrix(angle_axis, ceres::ColumnMajorAdapter3x3(R.data()));
  return R;
}

template <typename T>
void angle_axis_from_rotation(const Eigen::Matrix<T, 3, 3>& R, T* angle_axis) {
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(R.data()), angle_axis);
}

// A rigid transform as 6 parameters about a fixed start T0: rotation R0·exp([δ]×), translation t. Perturbing about
// the start keeps the angle-axis far from its singularity at 2π, whatever rotation T0 has.
struct Perturbed {
  Eigen::Isometry3d T0;
  double params[6];
  explicit Perturbed(const Eigen::Isometry3d& start) : T0(start) {
    std::fill(params, params + 3, 0.0);
    for (int k = 0; k < 3; ++k) params[3 + k] = start.translation()[k];
  }
  Eigen::Isometry3d value() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = T0.linear() * rotation_from_angle_axis(params);
    T.translation() = Eigen::Vector3d(params[3], params[4], params[5]);
    return T;
  }
};

// The 6 residuals of a pose error, all in mm: the rotation error's angle-axis (rad) times weight (mm/rad), then the
// translation error.
template <typename T>
void weighted_residual(const Eigen::Matrix<T, 3, 3>& rotation_error, const Eigen::Matrix<T, 3, 1>& translation_error_mm,
                       double weight, T* residual) {
  angle_axis_from_rotation(rotation_error, residual);
  for (int k = 0; k < 3; ++k) {
    residual[k] *= T(weight);
    residual[3 + k] = translation_error_mm[k];
  }
}

// AX = XB for one motion, with X = Perturbed(X0): weight·log(R_A R_X R_Bᵀ R_Xᵀ) and t(A·X) - t(X·B), all in mm.
struct MotionCost {
  Eigen::Isometry3d A, B;
  Eigen::Matrix3d R_X0;
  double weight;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    const Eigen::Matrix<T, 3, 3> R_X = R_X0.cast<T>() * rotation_from_angle_axis(x);
    const Eigen::Matrix<T, 3, 1> t_X(x[3], x[4], x[5]);
    const Eigen::Matrix<T, 3, 3> R_A = A.linear().cast<T>(), R_B = B.linear().cast<T>();
    weighted_residual<T>(R_A * R_X * R_B.transpose() * R_X.transpose(),
                         R_A * t_X + A.translation().cast<T>() - R_X * B.translation().cast<T>() - t_X, weight, residual);
    return true;
  }
};

// Equation 2's prediction W·(A_i·X) of one measured camera pose B_i, with W = Perturbed(W0).
struct PoseCost {
  Eigen::Isometry3d AX, B;
  Eigen::Matrix3d R_W0;
  double weight;
  template <typename T>
  bool operator()(const T* w, T* residual) const {
    const Eigen::Matrix<T, 3, 3> R_W = R_W0.cast<T>() * rotation_from_angle_axis(w);
    weighted_residual<T>(B.linear().transpose().cast<T>() * R_W * AX.linear().cast<T>(),
                         R_W * AX.translation().cast<T>() + Eigen::Matrix<T, 3, 1>(w[3], w[4], w[5]) -
                             B.translation().cast<T>(),
                         weight, residual);
    return true;
  }
};

// Tolerances far below any real noise, so that noise-free pairs give X to ~1e-10.
int solve(ceres::Problem* problem) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  return static_cast<int>(summary.iterations.size());
}

Eigen::Isometry3d relative(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) { return from.inverse() * to; }

std::string axis_text(const Eigen::Vector3d& u) {
  char buf[96];
  auto clean = [](double v) { return std::abs(v) < 5e-4 ? 0.0 : v; };  // no "-0.000"
  std::snprintf(buf, sizeof buf, "[%.3f %.3f %.3f]", clean(u[0]), clean(u[1]), clean(u[2]));
  return buf;
}

// Park & Martin take X's rotation from the rotation axes of the motions: with every axis parallel (or no rotation)
// X's rotation about that axis, and its translation along it, are free, and OpenCV returns noise without a word.
void require_two_rotation_axes(const std::vector<HandEyePair>& pairs, const std::vector<std::pair<int, int>>& motions,
                               const HandEyeOptions& options, const std::string& source) {
  std::vector<Eigen::Vector3d> axes;
  double largest_deg = 0;
  for (const auto& [a, b] : motions) {
    const Eigen::AngleAxisd rotation(relative(pairs[a].A, pairs[b].A).linear());
    largest_deg = std::max(largest_deg, rotation.angle() * kDegPerRad);
    if (rotation.angle() * kDegPerRad >= options.min_motion_rotation_deg) axes.push_back(rotation.axis());
  }
  if (axes.size() < 2)
    fail_at(source, 0,
            "the robot poses hardly rotate (largest rotation between two poses " + number_text(largest_deg, 3) +
                "°, fewer than 2 motions of at least " + number_text(options.min_motion_rotation_deg, 3) +
                "°): hand-eye calibration (Park & Martin) needs rotations about at least two non-parallel axes");
  // The dominant axis line (sign-free), then how far the farthest axis leaves it.
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& u : axes) scatter += u * u.transpose();
  Eigen::Vector3d dominant = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvectors().col(2);
  Eigen::Index largest;
  dominant.cwiseAbs().maxCoeff(&largest);
  if (dominant[largest] < 0) dominant = -dominant;  // a line: print its direction with a positive main component
  double spread_deg = 0;
  for (const auto& u : axes)
    spread_deg = std::max(spread_deg, std::acos(std::min(1.0, std::abs(u.dot(dominant)))) * kDegPerRad);
  if (spread_deg < options.min_axis_spread_deg)
    fail_at(source, 0,
            "degenerate motions: every relative rotation of the robot is about one axis (all within " +
                number_text(spread_deg, 3) + "° of the end-effector axis " + axis_text(dominant) +
                "); hand-eye calibration (Park & Martin) needs rotations about at least two non-parallel axes: add "
                "poses turned about another axis");
}

cv::Mat cv_matrix(const Eigen::MatrixXd& M) {
  cv::Mat out;
  cv::eigen2cv(M, out);
  return out;
}

// OpenCV's arguments in our frames: gripper2base = A_i = T_base_ee, target2cam = T_cam_target = B_i⁻¹, and its
// cam2gripper = T_ee_cam = X.
Eigen::Isometry3d park_martin(const std::vector<HandEyePair>& pairs) {
  std::vector<cv::Mat> R_gripper2base, t_gripper2base, R_target2cam, t_target2cam;
  for (const auto& p : pairs) {
    const Eigen::Isometry3d T_cam_target = p.B.inverse();
    R_gripper2base.push_back(cv_matrix(p.A.linear()));
    t_gripper2base.push_back(cv_matrix(p.A.translation()));
    R_target2cam.push_back(cv_matrix(T_cam_target.linear()));
    t_target2cam.push_back(cv_matrix(T_cam_target.translation()));
  }
  cv::Mat R_cam2gripper, t_cam2gripper;
  cv::calibrateHandEye(R_gripper2base, t_gripper2base, R_target2cam, t_target2cam, R_cam2gripper, t_cam2gripper,
                       cv::CALIB_HAND_EYE_PARK);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(R_cam2gripper, R);
  cv::cv2eigen(t_cam2gripper, t);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();  // exactly orthonormal
  X.translation() = t;
  return X;
}

Eigen::Isometry3d refine_X(const std::vector<HandEyePair>& pairs, const std::vector<std::pair<int, int>>& motions,
                           const Eigen::Isometry3d& X0, double weight, int* iterations) {
  Perturbed X(X0);
  ceres::Problem problem;
  for (const auto& [a, b] : motions)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<MotionCost, 6, 6>(new MotionCost{
                                 relative(pairs[a].A, pairs[b].A), relative(pairs[a].B, pairs[b].B), X0.linear(), weight}),
                             nullptr, X.params);
  *iterations = solve(&problem);
  return X.value();
}

// Only W = B_cal·X⁻¹·A_cal⁻¹ enters equation 2, so A_cal/B_cal are one free choice plus W. Keeping a measured pair as
// the paper does puts that pair's camera noise into every predicted pose; fitting W to all pairs averages it out.
Eigen::Isometry3d fit_target_base(const std::vector<HandEyePair>& pairs, const Eigen::Isometry3d& X, double weight) {
  const Eigen::Isometry3d W0 = pairs[0].B * X.inverse() * pairs[0].A.inverse();
  Perturbed W(W0);
  ceres::Problem problem;
  for (const auto& p : pairs)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PoseCost, 6, 6>(new PoseCost{p.A * X, p.B, W0.linear(), weight}), nullptr,
        W.params);
  solve(&problem);
  return W.value();
}

HandEyeSolution evaluate(const std::vector<HandEyePair>& pairs, const std::vector<std::pair<int, int>>& motions,
                         const Eigen::Isometry3d& X, double weight) {
  HandEyeSolution s;
  s.T_target_base = fit_target_base(pairs, X, weight);
  s.hand_eye.X = X;
  s.hand_eye.A_cal = pairs[0].A;
  s.hand_eye.B_cal = s.T_target_base * pairs[0].A * X;
  std::vector<double> sum_deg2(pairs.size(), 0.0), sum_mm2(pairs.size(), 0.0);
  std::vector<int> count(pairs.size(), 0);
  for (const auto& [a, b] : motions) {
    const PoseResidual r = motion_residual(relative(pairs[a].A, pairs[b].A), relative(pairs[a].B, pairs[b].B), X);
    s.motion_residuals.push_back(r);
    const double rotation_mm = r.rotation_deg / kDegPerRad * weight;
    s.cost += rotation_mm * rotation_mm + r.translation_mm * r.translation_mm;
    for (int i : {a, b}) {
      sum_deg2[i] += r.rotation_deg * r.rotation_deg;
      sum_mm2[i] += r.translation_mm * r.translation_mm;
      ++count[i];
    }
  }
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    s.pair_motion_rms.push_back({std::sqrt(sum_deg2[i] / count[i]), std::sqrt(sum_mm2[i] / count[i])});
    s.pose_residuals.push_back(pose_residual(pairs[i].B, camera_pose_from_robot(s.hand_eye, pairs[i].A)));
  }
  s.motion_stats = residual_stats(s.motion_residuals);
  s.pose_stats = residual_stats(s.pose_residuals);
  return s;
}

}  // namespace

ResidualStats residual_stats(const std::vector<PoseResidual>& residuals) {
  ResidualStats s;
  if (residuals.empty()) return s;
  for (const auto& r : residuals) {
    s.mean_deg += r.rotation_deg;
    s.rms_deg += r.rotation_deg * r.rotation_deg;
    s.max_deg = std::max(s.max_deg, r.rotation_deg);
    s.mean_mm += r.translation_mm;
    s.rms_mm += r.translation_mm * r.translation_mm;
    s.max_mm = std::max(s.max_mm, r.translation_mm);
  }
  const double n = static_cast<double>(residuals.size());
  s.mean_deg /= n;
  s.mean_mm /= n;
  s.rms_deg = std::sqrt(s.rms_deg / n);
  s.rms_mm = std::sqrt(s.rms_mm / n);
  return s;
}

PoseResidual motion_residual(const Eigen::Isometry3d& A_ab, const Eigen::Isometry3d& B_ab, const Eigen::Isometry3d& X) {
  const Eigen::Isometry3d AX = A_ab * X, XB = X * B_ab;
  return pose_residual(XB, AX);
}

PoseResidual pose_residual(const Eigen::Isometry3d& measured, const Eigen::Isometry3d& predicted) {
  return {rotation_angle_rad(measured.linear().transpose() * predicted.linear()) * kDegPerRad,
          (predicted.translation() - measured.translation()).norm()};
}

HandEyeCalibration calibrate_hand_eye(const std::vector<HandEyePair>& pairs, const HandEyeOptions& options,
                                      const std::string& source) {
  if (pairs.size() < 3)
    fail_at(source, 0,
            "only " + std::to_string(pairs.size()) +
                " pose pair(s); hand-eye calibration needs at least 3 (two relative motions about non-parallel axes)");
  if (!(options.rotation_weight_mm_per_rad > 0))
    fail("hand-eye rotation weight = " + number_text(options.rotation_weight_mm_per_rad) + " mm/rad: must be > 0");
  HandEyeCalibration c;
  for (int a = 0; a < static_cast<int>(pairs.size()); ++a)
    for (int b = a + 1; b < static_cast<int>(pairs.size()); ++b) c.motions.emplace_back(a, b);
  require_two_rotation_axes(pairs, c.motions, options, source);

  const double weight = options.rotation_weight_mm_per_rad;
  const Eigen::Isometry3d X_park_martin = park_martin(pairs);
  c.park_martin = evaluate(pairs, c.motions, X_park_martin, weight);
  c.refined = evaluate(pairs, c.motions, refine_X(pairs, c.motions, X_park_martin, weight, &c.refine_iterations), weight);
  return c;
}

}  // namespace c3reg
