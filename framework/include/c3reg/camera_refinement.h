// Refining the hand-eye transform X and the video/pose-log time offset together with the model transform, the
// paper's own proposal for its drift ("co-optimizing both the model transformation and the handeye
// transformation"). This is the algorithm: the 13 parameters, the keyframe cameras they give, which of them the
// trajectory can observe at all, and how a result turns back into a hand-eye calibration and a sync offset that
// rendergt, landscape and evaluate read from result.yaml in place of the config's.
//
// Parameters, in a search's absolute units (rad, mm, s):
//   0-5   the model transform about a pivot, as EdgeObjective: M = M0 · P · D(p) · P⁻¹;
//   6-11  a correction E of the hand-eye calibration, a rigid motion in the camera frame (rotation about the
//         camera centre, then translation): every camera pose B becomes B · E;
//   12    the time offset dt added to every frame's pose-log time.
// Keyframe k's camera in the model frame is M⁻¹ · B(t_k + dt) · E, B from eq. 2 with the config's X.
//
// Why E on the right of B: with eq. 2's B = B_cal · X⁻¹ · A_cal⁻¹ · A · X, the calibration X' = X · E gives
// B' = G · B · E with G = B_cal · E⁻¹ · B_cal⁻¹ the same for every frame; a constant world motion is what the
// model transform absorbs (M' = G · M), so a search over (M, E) is a search over (M, X) with no coupling through
// where the world's origin lies.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "c3reg/hand_eye.h"
#include "c3reg/pose_log.h"
#include "c3reg/transform.h"

namespace c3reg {

constexpr int kJointParams = 13;
using JointParams = Eigen::Matrix<double, kJointParams, 1>;

// Parameter i's name ("model_alpha", ..., "handeye_tz", "time_offset"), its display unit and value.
std::string joint_param_name(int i);
const char* joint_param_unit(int i);             // deg, mm or s
double joint_param_display(int i, double value);  // rad → deg for the angles

// The keyframe cameras as a function of the 13 parameters.
class CameraTrajectoryModel {
 public:
  // keyframe_time_s: each keyframe's pose-log time at dt = 0. T_center: M0 (world <- model); pivot in its model
  // frame (mm). The log must cover every keyframe time.
  CameraTrajectoryModel(const PoseLog& log, const HandEye& hand_eye, std::vector<double> keyframe_time_s,
                        const Eigen::Isometry3d& T_center, const Eigen::Vector3d& pivot_model_mm);

  Eigen::Isometry3d model_transform(const JointParams& p) const;  // M (world <- model)
  Eigen::Isometry3d T_model_camera(const JointParams& p, std::size_t k) const;
  std::vector<Eigen::Isometry3d> T_model_camera(const JointParams& p) const;  // every keyframe's
  std::size_t keyframes() const { return keyframe_time_s_.size(); }
  // The largest |dt| for which every keyframe time stays inside the log.
  double time_margin_s() const;

  // A result in the calibration's own terms: X' = X · E, the same A_cal and B_cal, pose_start + dt, and the model
  // transform G · M that gives the same cameras through eq. 2 with X' (see above).
  struct Applied {
    HandEye hand_eye;
    double time_offset_s = 0;
    Eigen::Isometry3d T_world_model = Eigen::Isometry3d::Identity();
  };
  Applied apply(const JointParams& p) const;

 private:
  const PoseLog& log_;
  HandEye hand_eye_;
  std::vector<double> keyframe_time_s_;
  Eigen::Isometry3d T_center_;
  Eigen::Vector3d pivot_model_mm_;
};

// Which hand-eye and time parameters the keyframe trajectory can observe at all, whatever the images show.
// The loss sees only the cameras in the model frame; a parameter whose effect on them the other free parameters
// can reproduce (pure translation along a straight lumen moves every camera alike when E translates, and the model
// transform's translation does the same) has no minimum of its own. Each column of J (6 per keyframe: the camera's
// rotation in rad × lever_mm, its translation in mm) is the effect of moving one parameter across its half-range;
// a parameter's observable fraction is the part of its column that no combination of the other free columns
// reproduces (1: none of it, 0: all of it).
struct Observability {
  std::vector<double> fraction;  // per parameter (kJointParams); 0 for a parameter that is not free
  std::vector<bool> free;        // after fix_unobservable: the parameters still searched
  std::vector<int> fixed;        // parameters fixed as unobservable, in the order they were fixed
};
// The pose Jacobian, 6K × kJointParams, columns as above (central differences of T_model_camera).
Eigen::MatrixXd camera_pose_jacobian(const CameraTrajectoryModel& model, const JointParams& at,
                                     const JointParams& half_range, double lever_mm);
std::vector<double> observable_fractions(const Eigen::MatrixXd& J, const std::vector<bool>& free);
// Starting from `free`, fixes the least observable camera parameter (6-12) while one is below min_fraction, and
// recomputes the fractions of the rest each time (one fixed can make another observable). Model parameters stay.
Observability fix_unobservable(const Eigen::MatrixXd& J, std::vector<bool> free, double min_fraction);

}  // namespace c3reg
