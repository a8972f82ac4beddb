// Model transform parameters (C3VD's X-Y-Z Euler convention), registration error and matrix flattening.
#include "c3reg/transform.h"

#include <Eigen/SVD>
#include <cmath>
#include <cstdio>

#include "c3reg/error.h"

namespace c3reg {
namespace {

constexpr double kRigidTolerance = 1e-4;

Eigen::Isometry3d isometry_from_matrix(const Eigen::Matrix4d& M, const std::string& where) {
  const std::string problem = rigidity_problem(M);
  if (!problem.empty()) fail(where + ": not a rigid transform: " + problem);
  // Values read from text are orthonormal only to their printed precision; Isometry3d::inverse() transposes, so
  // use the nearest exact rotation (U·Vᵀ of the SVD).
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M.topLeftCorner<3, 3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

void require_16(const std::vector<double>& values, const std::string& where) {
  if (values.size() != 16)
    fail(where + ": expected 16 values of a 4x4 matrix, found " + std::to_string(values.size()));
}

}  // namespace

Eigen::Isometry3d transform_from_params(const TransformParams& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(p[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(p[1], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(p[0], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = p.tail<3>();
  return T;
}

TransformParams params_from_transform(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  // R = Rz(γ)Ry(β)Rx(α): R(2,0) = -sin β, R(2,1) = cos β sin α, R(2,2) = cos β cos α, R(1,0)/R(0,0) = tan γ.
  const double cos_beta = std::hypot(R(0, 0), R(1, 0));
  const double beta = std::atan2(-R(2, 0), cos_beta);
  // At (or near) gimbal lock R(2,1) and R(2,2) are both ~0 and α is arbitrary (or ill-conditioned); γ is then
  // taken from R·Rx(α)ᵀ = Rz(γ)Ry(β), whose middle column is (-sin γ, cos γ, 0) whatever β, so the pair always
  // rebuilds R instead of carrying two independent rounding errors.
  const double alpha = cos_beta < 1e-12 ? 0.0 : std::atan2(R(2, 1), R(2, 2));
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  const double gamma = std::atan2(R(0, 2) * sa - R(0, 1) * ca, R(1, 1) * ca - R(1, 2) * sa);
  TransformParams p;
  p << alpha, beta, gamma, T.translation();
  return p;
}

TransformError transform_error(const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_final) {
  const Eigen::Isometry3d T_error = T_gt.inverse() * T_final;
  const TransformParams p = params_from_transform(T_error);
  TransformError e;
  e.rotation_deg = p.head<3>().norm() * 180.0 / M_PI;
  e.translation_mm = T_error.translation().norm();
  return e;
}

std::string rigidity_problem(const Eigen::Matrix4d& M) {
  if (!M.allFinite()) return "it has a non-finite entry";
  const Eigen::RowVector4d bottom = M.row(3);
  if ((bottom - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > kRigidTolerance)
    return "bottom row is " + number_text(bottom[0]) + " " + number_text(bottom[1]) + " " + number_text(bottom[2]) +
           " " + number_text(bottom[3]) + ", expected 0 0 0 1";
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > kRigidTolerance)
    return "rotation is not orthonormal (max |RᵀR - I| = " + number_text(off) + " > 1e-4)";
  const double det = R.determinant();
  if (det < 0) return "det(R) = " + number_text(det) + ", expected +1 (a reflection, not a rotation)";
  return "";
}

std::vector<double> matrix_row_major(const Eigen::Isometry3d& T) {
  std::vector<double> v;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) v.push_back(T.matrix()(r, c));
  return v;
}

std::vector<double> matrix_column_major(const Eigen::Isometry3d& T) {
  std::vector<double> v;
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) v.push_back(T.matrix()(r, c));
  return v;
}

Eigen::Isometry3d isometry_from_row_major(const std::vector<double>& values, const std::string& where) {
  require_16(values, where);
  return isometry_from_matrix(Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(values.data()), where);
}

Eigen::Isometry3d isometry_from_column_major(const std::vector<double>& values, const std::string& where) {
  require_16(values, where);
  return isometry_from_matrix(Eigen::Map<const Eigen::Matrix4d>(values.data()), where);
}

}  // namespace c3reg
