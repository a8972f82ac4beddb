// How well the loss pins down the registered model transform: a standard deviation per parameter, in degrees and
// mm, in the registration's own parametrization about the result (T = T_result · P · D(δ) · P⁻¹, P the keyframe
// cameras' mean position in the model frame, so the six are nearly decoupled).
//
// The covariance is the sum of three terms, each in those parameters:
// - tiles: a block jackknife. Each keyframe image is cut into tiles; leaving one tile of one keyframe out moves
//   the objective's minimum a little, found by one Newton step on the loss's curvature (H⁻¹·g, H and g from
//   central differences at the result, no new search). Their spread is the answer's sampling spread over image
//   regions.
// - keyframes: the spread of the keyframes' own minima (each one's Newton step), which sees what the tiles of one
//   image share: that frame's own distortion of the target depth.
// - resolution: both of those are spreads within the data, and a misplacement that every edge shares (edge
//   localization on blurred depth, the finest stage's pixel size) shows in neither. It is modelled as a systematic
//   cross-edge error of edge_error_px pixels of the finest stage: c²·F⁻¹, F the mean of j·jᵀ over the rendered
//   edge pixels, j how far each pixel moves across its edge per unit of each parameter. Its size is chosen on
//   synthetic runs with known truth (docs/results.md), not derived.
// A loss with no curvature in some direction has no minimum there, and is reported as such.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <string>
#include <vector>

#include "c3reg/edge_objective.h"
#include "c3reg/mesh.h"
#include "c3reg/transform.h"

namespace c3reg {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// The resolution term's edge error when neither the config nor the loss names one: the value calibrated for the
// paper's edge product (docs/results.md, "Calibrating the uncertainty"), conservative for the losses measured.
constexpr double kDefaultEdgeErrorPx = 0.2;

struct EdgeErrorChoice {
  double px = kDefaultEdgeErrorPx;
  std::string from;  // "config", "loss 'NAME' (calibrated)" or "default (loss 'NAME' is not calibrated)"
};
// quality.edge_error_px when it is set (> 0), else the loss's calibrated value, else kDefaultEdgeErrorPx.
EdgeErrorChoice choose_edge_error_px(double configured_px, const Loss& loss, const std::string& loss_name);

struct UncertaintySettings {
  int tiles = 4;                             // per side of each keyframe image: tiles² blocks per keyframe
  // The resolution term: the registration is taken to misplace the rendered edges by this many pixels of its
  // finest stage, all in the same way (a systematic error, which no spread within the data can show).
  EdgeErrorChoice edge_error;
  TransformParams step = TransformParams::Constant(0.01);  // central-difference step per parameter (rad, mm)
  int threads = 1;
};

struct UncertaintyEstimate {
  Eigen::Vector3d pivot_model_mm = Eigen::Vector3d::Zero();
  Matrix6d hessian = Matrix6d::Zero();     // of the mean loss, per rad² / mm² / rad·mm
  TransformParams gradient = TransformParams::Zero();
  bool positive_definite = false;          // the result is at a minimum of the loss's local quadratic
  Matrix6d covariance = Matrix6d::Zero();  // rad, mm; infinite where not positive_definite: tiles + keyframes
  Matrix6d covariance_tiles = Matrix6d::Zero();      // the block jackknife over image tiles alone
  Matrix6d covariance_keyframes = Matrix6d::Zero();  // the spread of the keyframes' own minima alone
  Matrix6d covariance_resolution = Matrix6d::Zero(); // a systematic edge error of edge_error_px alone
  int keyframe_dof = 0;                    // degrees of freedom of that spread (infinite covariance when <= 0)
  TransformParams sigma = TransformParams::Zero();   // sqrt of the diagonal (rad, mm)
  TransformParams newton_step = TransformParams::Zero();  // −H⁻¹g: where the local quadratic's minimum lies
  double roll_sigma_rad = 0;               // about the keyframe cameras' mean viewing axis (the lumen's)
  int blocks = 0;                          // jackknife blocks with valid pixels
  long evaluations = 0;                    // keyframe renders spent
  double loss_at_result = 0;
  EdgeErrorChoice edge_error;              // the resolution term's c, and where it came from
};

// camera: the objective's own (at its scale), for the resolution term's projections.
UncertaintyEstimate estimate_uncertainty(const EdgeObjective& objective, const CameraModel& camera,
                                         const Eigen::Isometry3d& T_result, const UncertaintySettings& settings);

// The resolution term alone: c² · F⁻¹, F the mean over the rendered edge pixels of every keyframe of j·jᵀ, j the
// motion of the pixel across its edge (along the depth gradient) per unit of each parameter (px per rad, per mm).
Matrix6d resolution_covariance(const EdgeObjective& objective, const CameraModel& camera,
                               const Eigen::Isometry3d& T_result, const Eigen::Vector3d& pivot_model_mm,
                               double edge_error_px);

// What resolution_covariance inverts, for any n parameters: the mean over the rendered edge pixels of every
// keyframe of j·jᵀ, j the motion of the pixel across its edge (px) per unit of each parameter. T_model_camera[k]
// is keyframe k's camera at the result, moved_camera(k, i, s) the same with parameter i moved by s (central
// differences of ±step). *pixels receives the number of edge pixels (0: F is zero).
Eigen::MatrixXd edge_information(const EdgeObjective& objective, const CameraModel& camera,
                                 const std::vector<Eigen::Isometry3d>& T_model_camera, int n, double step,
                                 const std::function<Eigen::Isometry3d(std::size_t, int, double)>& moved_camera,
                                 long* pixels);

// The arithmetic of the estimate, apart from the renders (so it can be checked on closed-form losses).
// Stencil point p of step h: 0 is the centre; 1 + 2i and 2 + 2i are +h_i and −h_i along axis i; the 60 after
// them the (±h_i, ±h_j) corners of each pair i < j. full[p][k] is keyframe k's loss at point p; tile[p][k][b]
// the same with tile b of keyframe k left out (read at the 12 axis points only). Fills hessian, gradient,
// positive_definite, covariance, sigma, newton_step, blocks and loss_at_result.
std::vector<TransformParams> uncertainty_stencil(const TransformParams& h);
void jackknife_from_losses(const std::vector<std::vector<double>>& full,
                           const std::vector<std::vector<std::vector<double>>>& tile, const TransformParams& h,
                           UncertaintyEstimate* out);

// The RMS displacement of the mesh's vertices that the covariance implies (a first-order propagation): the
// uncertainty of mTRE. Infinite when the covariance is.
double vertex_displacement_sigma_mm(const Mesh& mesh, const Eigen::Vector3d& pivot_model_mm, const Matrix6d& covariance);

// The six parameter names of TransformParams and their display units, for reports.
// Parameter i's display unit ("deg" for the angles, "mm"), and its key in result.yaml's per-parameter maps
// ("alpha_deg", ..., "tz_mm").
const char* transform_param_unit(int i);
std::string transform_param_key(int i);
const char* transform_param_name(int i);          // alpha, beta, gamma, tx, ty, tz
double transform_param_display(int i, double v);  // rad → deg for the angles, mm as is

}  // namespace c3reg
