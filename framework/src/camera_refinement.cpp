// The 13 parameters of a hand-eye and time-offset refinement, and what the trajectory can observe of them.
#include "c3reg/camera_refinement.h"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <limits>

#include "c3reg/error.h"

namespace c3reg {

namespace {
constexpr double kPi = 3.14159265358979323846;
const char* const kNames[kJointParams] = {"model_alpha", "model_beta", "model_gamma", "model_tx",   "model_ty",
                                          "model_tz",    "handeye_alpha", "handeye_beta", "handeye_gamma",
                                          "handeye_tx",  "handeye_ty",  "handeye_tz",  "time_offset"};

bool is_angle(int i) { return (i >= 0 && i < 3) || (i >= 6 && i < 9); }

// The correction E of parameters 6-11: rotation about the camera centre, then translation (camera frame, mm).
Eigen::Isometry3d handeye_correction(const JointParams& p) {
  TransformParams e;
  e << p[6], p[7], p[8], p[9], p[10], p[11];
  return transform_from_params(e);
}
}  // namespace

std::string joint_param_name(int i) { return kNames[i]; }
const char* joint_param_unit(int i) { return is_angle(i) ? "deg" : i == 12 ? "s" : "mm"; }
double joint_param_display(int i, double value) { return is_angle(i) ? value * 180 / kPi : value; }

CameraTrajectoryModel::CameraTrajectoryModel(const PoseLog& log, const HandEye& hand_eye,
                                             std::vector<double> keyframe_time_s, const Eigen::Isometry3d& T_center,
                                             const Eigen::Vector3d& pivot_model_mm)
    : log_(log),
      hand_eye_(hand_eye),
      keyframe_time_s_(std::move(keyframe_time_s)),
      T_center_(T_center),
      pivot_model_mm_(pivot_model_mm) {
  if (keyframe_time_s_.empty()) fail("internal error: a camera refinement without keyframes");
  if (time_margin_s() < 0) fail(log.path() + ": does not cover every refinement keyframe's time");
}

Eigen::Isometry3d CameraTrajectoryModel::model_transform(const JointParams& p) const {
  const Eigen::Translation3d to_pivot(pivot_model_mm_);
  return T_center_ * to_pivot * transform_from_params(p.head<6>()) * to_pivot.inverse();
}

Eigen::Isometry3d CameraTrajectoryModel::T_model_camera(const JointParams& p, std::size_t k) const {
  return model_transform(p).inverse() * camera_pose_from_robot(hand_eye_, log_.at(keyframe_time_s_[k] + p[12])) *
         handeye_correction(p);
}

std::vector<Eigen::Isometry3d> CameraTrajectoryModel::T_model_camera(const JointParams& p) const {
  const Eigen::Isometry3d T_model_world = model_transform(p).inverse();
  const Eigen::Isometry3d E = handeye_correction(p);
  std::vector<Eigen::Isometry3d> out;
  out.reserve(keyframe_time_s_.size());
  for (double t : keyframe_time_s_) out.push_back(T_model_world * camera_pose_from_robot(hand_eye_, log_.at(t + p[12])) * E);
  return out;
}

double CameraTrajectoryModel::time_margin_s() const {
  double margin = std::numeric_limits<double>::infinity();
  for (double t : keyframe_time_s_) margin = std::min({margin, t - log_.first_time_s(), log_.last_time_s() - t});
  return margin;
}

CameraTrajectoryModel::Applied CameraTrajectoryModel::apply(const JointParams& p) const {
  Applied out;
  const Eigen::Isometry3d E = handeye_correction(p);
  out.hand_eye = hand_eye_;
  out.hand_eye.X = hand_eye_.X * E;
  out.time_offset_s = p[12];
  const Eigen::Isometry3d G = hand_eye_.B_cal * E.inverse() * hand_eye_.B_cal.inverse();
  out.T_world_model = G * model_transform(p);
  return out;
}

Eigen::MatrixXd camera_pose_jacobian(const CameraTrajectoryModel& model, const JointParams& at,
                                     const JointParams& half_range, double lever_mm) {
  const std::size_t K = model.keyframes();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(6 * K), kJointParams);
  for (int i = 0; i < kJointParams; ++i) {
    // A thousandth of the half-range: linear for every parameter, far above rounding.
    const double h = 1e-3 * half_range[i];
    if (!(h > 0)) continue;
    JointParams plus = at, minus = at;
    plus[i] += h;
    minus[i] -= h;
    const std::vector<Eigen::Isometry3d> P = model.T_model_camera(plus), M = model.T_model_camera(minus);
    for (std::size_t k = 0; k < K; ++k) {
      // The motion between the two, in the camera's own frame: rotation vector and translation.
      const Eigen::Isometry3d d = M[k].inverse() * P[k];
      const Eigen::AngleAxisd aa(d.linear());
      const Eigen::Vector3d rotation = aa.angle() * aa.axis();
      const double per_half_range = half_range[i] / (2 * h);
      J.block<3, 1>(static_cast<Eigen::Index>(6 * k), i) = rotation * lever_mm * per_half_range;
      J.block<3, 1>(static_cast<Eigen::Index>(6 * k + 3), i) = d.translation() * per_half_range;
    }
  }
  return J;
}

std::vector<double> observable_fractions(const Eigen::MatrixXd& J, const std::vector<bool>& free) {
  std::vector<double> fraction(kJointParams, 0.0);
  for (int i = 0; i < kJointParams; ++i) {
    if (!free[i]) continue;
    const Eigen::VectorXd column = J.col(i);
    const double norm = column.norm();
    if (!(norm > 1e-12)) continue;  // moves no camera at all
    std::vector<int> others;
    for (int j = 0; j < kJointParams; ++j)
      if (j != i && free[j]) others.push_back(j);
    Eigen::MatrixXd Jo(J.rows(), static_cast<Eigen::Index>(others.size()));
    for (std::size_t c = 0; c < others.size(); ++c) Jo.col(static_cast<Eigen::Index>(c)) = J.col(others[c]);
    // The least-squares imitation of this column by the others; rank-deficient sets (two parameters that both do
    // what a third does) are fine for a complete orthogonal decomposition.
    const Eigen::VectorXd residual =
        others.empty() ? column : Eigen::VectorXd(column - Jo * Jo.completeOrthogonalDecomposition().solve(column));
    fraction[i] = residual.norm() / norm;
  }
  return fraction;
}

Observability fix_unobservable(const Eigen::MatrixXd& J, std::vector<bool> free, double min_fraction) {
  Observability out;
  std::vector<double> when_fixed(kJointParams, 0.0);  // a fixed parameter's fraction as it was fixed
  for (;;) {
    out.fraction = observable_fractions(J, free);
    int worst = -1;
    for (int i = 6; i < kJointParams; ++i)
      if (free[i] && out.fraction[i] < min_fraction && (worst < 0 || out.fraction[i] < out.fraction[worst])) worst = i;
    if (worst < 0) break;
    free[worst] = false;
    when_fixed[worst] = out.fraction[worst];
    out.fixed.push_back(worst);
  }
  for (int i : out.fixed) out.fraction[i] = when_fixed[i];
  out.free = free;
  return out;
}

}  // namespace c3reg
