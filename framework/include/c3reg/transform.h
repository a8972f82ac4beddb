// The model transform and its 6 parameters, as C3VD's `modelTransform`: [θα θβ θγ tx ty tz], X-Y-Z Euler angles
// in radians composed R = Rz(γ)·Ry(β)·Rx(α), translation in mm. Also the paper's registration error (eq. 8) and
// the flattening of 4x4 rigid transforms to 16 numbers for config and log files.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace c3reg {

using TransformParams = Eigen::Matrix<double, 6, 1>;  // [alpha beta gamma (rad), tx ty tz (mm)]

Eigen::Isometry3d transform_from_params(const TransformParams& params);
// Inverse of transform_from_params with beta in [-pi/2, pi/2]. At gimbal lock (beta = ±pi/2) only alpha ± gamma is
// defined; the split returned still rebuilds the same rotation.
TransformParams params_from_transform(const Eigen::Isometry3d& T);

struct TransformError {
  double rotation_deg = 0;    // norm of the Euler angles of T_gt⁻¹·T_final
  double translation_mm = 0;  // norm of its translation
};
// The paper's equation 8: T_error = T_gt⁻¹ · T_final, split into ‖θ‖ (Euler angles, our convention) and ‖t‖.
TransformError transform_error(const Eigen::Isometry3d& T_gt, const Eigen::Isometry3d& T_final);

// Why M is not a rigid transform ("" when it is): rotation block orthonormal within 1e-4, det(R) = +1, bottom
// row 0 0 0 1 (within 1e-4).
std::string rigidity_problem(const Eigen::Matrix4d& M);

// 16 values, row by row / column by column. The readers check the count and rigidity and throw Error whose
// message starts with `where` (a file and line, or a config key); the rotation is snapped to the nearest exact
// rotation so that later inverses are exact.
std::vector<double> matrix_row_major(const Eigen::Isometry3d& T);
std::vector<double> matrix_column_major(const Eigen::Isometry3d& T);
Eigen::Isometry3d isometry_from_row_major(const std::vector<double>& values, const std::string& where);
Eigen::Isometry3d isometry_from_column_major(const std::vector<double>& values, const std::string& where);

}  // namespace c3reg
