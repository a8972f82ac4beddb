// Omnidirectional calibration: Scaramuzza's linear initialization, then two Ceres stages (ray angles, which need no
// polynomial root and converge from afar; then reprojection error in px, which is what the toolbox minimizes).
#include "c3reg/recording/omni_calibration.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "c3reg/error.h"

namespace c3reg {
namespace {

// The polynomial is optimized as b_k = a_k·rho_n^k with rho_n the image's half diagonal: a2..a4 span six orders of
// magnitude, the b_k are all of the order of a0.
double normalizing_radius_px(int width_px, int height_px) { return 0.5 * std::hypot(width_px, height_px); }

// A corner the detector misplaced (a few px off, now and then at the image's periphery) must not drag the fit: past
// this error (px) the reprojection stage weighs it down (Cauchy); sub-pixel corners keep almost their full weight.
constexpr double kOutlierScalePx = 1.0;

// Intrinsics block: cx, cy, a0, b2, b3, b4, c, d, e.
constexpr int kIntrinsics = 9;

std::array<double, kIntrinsics> to_block(const OmniIntrinsics& k, double rho_n) {
  return {k.cx, k.cy, k.a0, k.a2 * rho_n * rho_n, k.a3 * std::pow(rho_n, 3), k.a4 * std::pow(rho_n, 4), k.c, k.d, k.e};
}

OmniIntrinsics from_block(const std::array<double, kIntrinsics>& b, double rho_n, int width_px, int height_px) {
  OmniIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.cx = b[0], k.cy = b[1], k.a0 = b[2];
  k.a2 = b[3] / (rho_n * rho_n), k.a3 = b[4] / std::pow(rho_n, 3), k.a4 = b[5] / std::pow(rho_n, 4);
  k.c = b[6], k.d = b[7], k.e = b[8];
  return k;
}

inline double scalar(double x) { return x; }
template <typename J, int N>
double scalar(const ceres::Jet<J, N>& x) {
  return x.a;
}

// The board point's position in the camera frame for pose (angle-axis, t).
template <typename T>
Eigen::Matrix<T, 3, 1> board_to_camera(const T* pose, const Eigen::Vector3d& X) {
  const T Xb[3] = {T(X.x()), T(X.y()), T(X.z())};
  T P[3];
  ceres::AngleAxisRotatePoint(pose, Xb, P);
  return Eigen::Matrix<T, 3, 1>(P[0] + pose[3], P[1] + pose[4], P[2] + pose[5]);
}

// Stage 1: the angle between the observed pixel's ray and the board point's direction (the cross product of the two
// unit vectors), times a0 so that it reads roughly in px near the centre.
struct RayCost {
  Eigen::Vector2d pixel;
  Eigen::Vector3d X;
  double rho_n, weight;
  template <typename T>
  bool operator()(const T* k, const T* pose, T* residual) const {
    const T du = T(pixel.x()) - k[0], dv = T(pixel.y()) - k[1];
    const T det = k[6] - k[7] * k[8];  // A = [[c, d], [e, 1]]
    const T up = (du - k[7] * dv) / det, vp = (k[6] * dv - k[8] * du) / det;
    const T s2 = (up * up + vp * vp) / (rho_n * rho_n);
    const T s = sqrt(s2 + T(1e-30));
    const Eigen::Matrix<T, 3, 1> ray = Eigen::Matrix<T, 3, 1>(up, vp, k[2] + s2 * (k[3] + s * (k[4] + s * k[5]))).normalized();
    const Eigen::Matrix<T, 3, 1> dir = board_to_camera(pose, X).normalized();
    const Eigen::Matrix<T, 3, 1> cross = ray.cross(dir);
    for (int i = 0; i < 3; ++i) residual[i] = T(weight) * cross[i];
    return true;
  }
};

// Stage 2: the reprojection error (px). Projection solves r·f(rho) = z·rho for rho; Newton runs on the values, then
// one more Newton step in the Jet type carries the exact implicit derivative d rho / d params.
struct ReprojectionCost {
  Eigen::Vector2d pixel;
  Eigen::Vector3d X;
  double rho_n;
  template <typename T>
  bool operator()(const T* k, const T* pose, T* residual) const {
    const Eigen::Matrix<T, 3, 1> P = board_to_camera(pose, X);
    const T r = sqrt(P.x() * P.x() + P.y() * P.y() + T(1e-30));
    const T z = P.z();
    // Values for the Newton solve.
    const double kv[6] = {scalar(k[0]), scalar(k[1]), scalar(k[2]), scalar(k[3]), scalar(k[4]), scalar(k[5])};
    const double rv = scalar(r), zv = scalar(z);
    auto Fv = [&](double rho) {
      const double s = rho / rho_n;
      return rv * (kv[2] + s * s * (kv[3] + s * (kv[4] + s * kv[5]))) - zv * rho;
    };
    auto dFv = [&](double rho) {
      const double s = rho / rho_n;
      return rv * s * (2 * kv[3] + s * (3 * kv[4] + s * 4 * kv[5])) / rho_n - zv;
    };
    // Start at the observed pixel's distorted radius (A is near the identity).
    double rho = std::hypot(pixel.x() - kv[0], pixel.y() - kv[1]);
    for (int i = 0; i < 30; ++i) {
      const double d = dFv(rho);
      if (!(std::abs(d) > 1e-12)) return false;
      const double step = Fv(rho) / d;
      rho -= step;
      if (!std::isfinite(rho) || rho < 0) return false;
      if (std::abs(step) < 1e-10) break;
    }
    const T s = T(rho / rho_n);
    const T FT = r * (k[2] + s * s * (k[3] + s * (k[4] + s * k[5]))) - z * T(rho);
    const T dFT = r * s * (T(2) * k[3] + s * (T(3) * k[4] + s * T(4) * k[5])) / rho_n - z;
    const T rho_T = T(rho) - FT / dFT;
    const T xp = P.x() * rho_T / r, yp = P.y() * rho_T / r;
    residual[0] = k[6] * xp + k[7] * yp + k[0] - T(pixel.x());
    residual[1] = k[8] * xp + yp + k[1] - T(pixel.y());
    return true;
  }
};

struct PartialPose {
  // r11, r12, r21, r22, t1, t2 after scaling to unit columns, and the two choices of (r31, r32).
  double r11, r12, r21, r22, t1, t2;
  double r31, r32;  // the + choice; the other is (-r31, -r32)
};

// Scaramuzza's first step: v·(r11 X + r12 Y + t1) - u·(r21 X + r22 Y + t2) = 0 for every corner (the ray and the
// point are parallel, whatever f is), solved by SVD; then r31, r32 and the scale from orthonormality.
PartialPose partial_pose(const std::vector<Eigen::Vector2d>& uv, const std::vector<Eigen::Vector3d>& X) {
  Eigen::MatrixXd M(uv.size(), 6);
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const double u = uv[i].x(), v = uv[i].y();
    M.row(i) << v * X[i].x(), v * X[i].y(), -u * X[i].x(), -u * X[i].y(), v, -u;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M, Eigen::ComputeFullV);
  Eigen::Matrix<double, 6, 1> h = svd.matrixV().col(5);
  const Eigen::Vector2d a(h[0], h[2]), b(h[1], h[3]);
  // (r31 + i r32)^2 = |b|^2 - |a|^2 - 2i a·b makes the columns orthogonal and equally long.
  const std::complex<double> w = std::sqrt(std::complex<double>(b.squaredNorm() - a.squaredNorm(), -2 * a.dot(b)));
  const double scale = 1.0 / std::sqrt(a.squaredNorm() + w.real() * w.real());
  PartialPose p{h[0] * scale, h[1] * scale, h[2] * scale, h[3] * scale, h[4] * scale, h[5] * scale,
                w.real() * scale, w.imag() * scale};
  // The point lies along its ray, not opposite it: (P_x, P_y) points the way (u, v) does.
  double along = 0;
  for (std::size_t i = 0; i < uv.size(); ++i)
    along += uv[i].x() * (p.r11 * X[i].x() + p.r12 * X[i].y() + p.t1) +
             uv[i].y() * (p.r21 * X[i].x() + p.r22 * X[i].y() + p.t2);
  if (along < 0) {
    p.r11 = -p.r11, p.r12 = -p.r12, p.r21 = -p.r21, p.r22 = -p.r22, p.t1 = -p.t1, p.t2 = -p.t2;
    p.r31 = -p.r31, p.r32 = -p.r32;
  }
  return p;
}

struct LinearFit {
  Eigen::VectorXd x;  // a0, b2, b3, b4, then each view's t3
  double residual = 0;
};

// Scaramuzza's second step: u·P_z = f(rho)·P_x and v·P_z = f(rho)·P_y, linear in a0, b2..b4 and each t3, for the
// given choice of sign of (r31, r32) per view.
LinearFit linear_fit(const std::vector<std::vector<Eigen::Vector2d>>& uv, const std::vector<Eigen::Vector3d>& X,
                     const std::vector<PartialPose>& poses, const std::vector<int>& signs, double rho_n) {
  const int n = static_cast<int>(uv.size());
  const int rows = 2 * static_cast<int>(X.size()) * n;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rows, 4 + n);
  Eigen::VectorXd rhs(rows);
  int row = 0;
  for (int i = 0; i < n; ++i) {
    const PartialPose& p = poses[i];
    const double r31 = signs[i] * p.r31, r32 = signs[i] * p.r32;
    for (std::size_t j = 0; j < X.size(); ++j) {
      const double u = uv[i][j].x(), v = uv[i][j].y();
      const double s = std::hypot(u, v) / rho_n;
      const double Px = p.r11 * X[j].x() + p.r12 * X[j].y() + p.t1, Py = p.r21 * X[j].x() + p.r22 * X[j].y() + p.t2;
      const double Pz0 = r31 * X[j].x() + r32 * X[j].y();
      for (int axis = 0; axis < 2; ++axis) {
        const double w = axis == 0 ? u : v, P = axis == 0 ? Px : Py;
        M(row, 0) = -P, M(row, 1) = -P * s * s, M(row, 2) = -P * s * s * s, M(row, 3) = -P * s * s * s * s;
        M(row, 4 + i) = w;
        rhs[row] = -w * Pz0;
        ++row;
      }
    }
  }
  LinearFit fit;
  fit.x = M.colPivHouseholderQr().solve(rhs);
  fit.residual = (M * fit.x - rhs).squaredNorm();
  return fit;
}

Eigen::Isometry3d pose_from(const PartialPose& p, int sign, double t3) {
  Eigen::Vector3d r1(p.r11, p.r21, sign * p.r31), r2(p.r12, p.r22, sign * p.r32);
  Eigen::Matrix3d R;
  R.col(0) = r1;
  R.col(1) = r2;
  R.col(2) = r1.cross(r2);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixU() * svd.matrixV().transpose();
  T.translation() = Eigen::Vector3d(p.t1, p.t2, t3);
  return T;
}

std::array<double, 6> pose_block(const Eigen::Isometry3d& T) {
  std::array<double, 6> b;
  const Eigen::Matrix3d R = T.linear();
  ceres::RotationMatrixToAngleAxis(ceres::ColumnMajorAdapter3x3(R.data()), b.data());
  for (int k = 0; k < 3; ++k) b[3 + k] = T.translation()[k];
  return b;
}

Eigen::Isometry3d pose_from_block(const std::array<double, 6>& b) {
  Eigen::Matrix3d R;
  ceres::AngleAxisToRotationMatrix(b.data(), ceres::ColumnMajorAdapter3x3(R.data()));
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(b[3], b[4], b[5]);
  return T;
}

ReprojectionStats combine(const std::vector<ReprojectionStats>& views, const std::vector<double>& sum_sq) {
  ReprojectionStats all;
  all.valid = true;
  double sum = 0, sq = 0;
  for (std::size_t i = 0; i < views.size(); ++i) {
    all.valid = all.valid && views[i].valid;
    all.count += views[i].count;
    all.unprojected += views[i].unprojected;
    all.max_px = std::max(all.max_px, views[i].max_px);
    sum += views[i].mean_px * views[i].count;
    sq += sum_sq[i];
  }
  if (all.count > 0) all.mean_px = sum / all.count, all.rms_px = std::sqrt(sq / all.count);
  return all;
}

// Per view and overall statistics through the camera the factory makes (invalid when it refuses the intrinsics).
void measure(const OmniIntrinsics& k, const std::vector<Eigen::Isometry3d>& poses,
             const std::vector<std::vector<cv::Point2f>>& views, const BoardGrid& board,
             const OmniCameraFactory& make_camera, std::vector<ReprojectionStats>* per_view, ReprojectionStats* all) {
  per_view->assign(views.size(), ReprojectionStats());
  std::unique_ptr<CameraModel> camera;
  try {
    camera = make_camera(k);
  } catch (const Error&) {
    *all = ReprojectionStats();
    return;
  }
  std::vector<double> sum_sq(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) {
    (*per_view)[i] = reprojection_stats(*camera, views[i], board, poses[i]);
    sum_sq[i] = (*per_view)[i].rms_px * (*per_view)[i].rms_px * (*per_view)[i].count;
  }
  *all = combine(*per_view, sum_sq);
}

void solve(ceres::Problem* problem, int* iterations) {
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_SCHUR;
  options.max_num_iterations = 200;
  options.function_tolerance = 1e-14;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-14;
  options.logging_type = ceres::SILENT;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  *iterations += static_cast<int>(summary.iterations.size());
}

}  // namespace

std::vector<Eigen::Vector3d> BoardGrid::points_mm() const {
  std::vector<Eigen::Vector3d> points;
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) points.emplace_back(i * square_mm, j * square_mm, 0.0);
  return points;
}

ReprojectionStats reprojection_stats(const CameraModel& camera, const std::vector<cv::Point2f>& corners,
                                     const BoardGrid& board, const Eigen::Isometry3d& T_cam_board) {
  const std::vector<Eigen::Vector3d> X = board.points_mm();
  ReprojectionStats s;
  s.valid = true;
  double sum = 0, sq = 0;
  for (std::size_t j = 0; j < X.size() && j < corners.size(); ++j) {
    Eigen::Vector2d pixel;
    if (!camera.project(T_cam_board * X[j], &pixel)) {
      ++s.unprojected;
      continue;
    }
    const double err = (pixel - Eigen::Vector2d(corners[j].x, corners[j].y)).norm();
    sum += err, sq += err * err;
    s.max_px = std::max(s.max_px, err);
    ++s.count;
  }
  if (s.count > 0) s.mean_px = sum / s.count, s.rms_px = std::sqrt(sq / s.count);
  return s;
}

OmniCalibration calibrate_omni(const std::vector<std::vector<cv::Point2f>>& views, const BoardGrid& board,
                               int width_px, int height_px, const OmniCameraFactory& make_camera) {
  if (board.cols < 2 || board.rows < 2 || !(board.square_mm > 0))
    fail("omni calibration: the board needs at least 2x2 inner corners and a positive square size (got " +
         std::to_string(board.cols) + "x" + std::to_string(board.rows) + ", " + number_text(board.square_mm) +
         " mm)");
  if (views.size() < 3)
    fail("omni calibration: " + std::to_string(views.size()) +
         " usable views; at least 3 are needed (9 intrinsics and 6 pose parameters per view)");
  const std::vector<Eigen::Vector3d> X = board.points_mm();
  for (std::size_t i = 0; i < views.size(); ++i)
    if (views[i].size() != X.size())
      fail("omni calibration: view " + std::to_string(i) + " has " + std::to_string(views[i].size()) +
           " corners; the " + std::to_string(board.cols) + "x" + std::to_string(board.rows) + " board has " +
           std::to_string(X.size()));
  const double rho_n = normalizing_radius_px(width_px, height_px);
  const int n = static_cast<int>(views.size());

  // Initialization: centre at the image centre, A = I.
  OmniCalibration out;
  OmniIntrinsics k0;
  k0.width_px = width_px, k0.height_px = height_px;
  k0.cx = 0.5 * (width_px - 1), k0.cy = 0.5 * (height_px - 1);
  std::vector<std::vector<Eigen::Vector2d>> uv(n);
  std::vector<PartialPose> partial(n);
  for (int i = 0; i < n; ++i) {
    for (const cv::Point2f& p : views[i]) uv[i].emplace_back(p.x - k0.cx, p.y - k0.cy);
    partial[i] = partial_pose(uv[i], X);
  }
  // Each view's sign of (r31, r32): negating it, t3 and f together solves the same equations, so a view alone
  // fits either sign equally well and only f > 0 (the board in front) tells them apart. Chosen per view, then
  // flipped while the joint fit improves, in case a view alone says little about a0.
  std::vector<int> signs(n, 1);
  for (int i = 0; i < n; ++i)
    if (linear_fit({uv[i]}, X, {partial[i]}, {1}, rho_n).x[0] < 0) signs[i] = -1;
  LinearFit fit = linear_fit(uv, X, partial, signs, rho_n);
  for (int sweep = 0; sweep < 3; ++sweep) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      signs[i] = -signs[i];
      const LinearFit f = linear_fit(uv, X, partial, signs, rho_n);
      if (f.residual < fit.residual) fit = f, changed = true;
      else signs[i] = -signs[i];
    }
    if (!changed) break;
  }
  if (fit.x[0] < 0) {
    for (int& sign : signs) sign = -sign;
    fit.x = -fit.x;
  }
  if (!(fit.x[0] > 0))
    fail("omni calibration: the linear initialization found no camera looking at the board (a0 = " +
         number_text(fit.x[0]) + "); check --board against the images' inner corners");
  k0.a0 = fit.x[0];
  k0.a2 = fit.x[1] / (rho_n * rho_n), k0.a3 = fit.x[2] / std::pow(rho_n, 3), k0.a4 = fit.x[3] / std::pow(rho_n, 4);
  out.initial = k0;
  for (int i = 0; i < n; ++i) out.initial_T_cam_board.push_back(pose_from(partial[i], signs[i], fit.x[4 + i]));
  measure(out.initial, out.initial_T_cam_board, views, board, make_camera, &out.initial_view_stats, &out.initial_stats);

  // Refinement.
  std::array<double, kIntrinsics> k = to_block(k0, rho_n);
  std::vector<std::array<double, 6>> poses;
  for (const Eigen::Isometry3d& T : out.initial_T_cam_board) poses.push_back(pose_block(T));
  {
    ceres::Problem problem;
    for (int i = 0; i < n; ++i)
      for (std::size_t j = 0; j < X.size(); ++j)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RayCost, 3, kIntrinsics, 6>(new RayCost{
                                     Eigen::Vector2d(views[i][j].x, views[i][j].y), X[j], rho_n, k0.a0}),
                                 nullptr, k.data(), poses[i].data());
    solve(&problem, &out.refine_iterations);
  }
  {
    ceres::Problem problem;
    for (int i = 0; i < n; ++i)
      for (std::size_t j = 0; j < X.size(); ++j)
        problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReprojectionCost, 2, kIntrinsics, 6>(
                                     new ReprojectionCost{Eigen::Vector2d(views[i][j].x, views[i][j].y), X[j], rho_n}),
                                 new ceres::CauchyLoss(kOutlierScalePx), k.data(), poses[i].data());
    solve(&problem, &out.refine_iterations);
  }
  out.refined = from_block(k, rho_n, width_px, height_px);
  for (const auto& b : poses) out.T_cam_board.push_back(pose_from_block(b));
  measure(out.refined, out.T_cam_board, views, board, make_camera, &out.view_stats, &out.stats);
  if (!out.stats.valid)
    fail("omni calibration: the refined intrinsics describe no camera (a0 = " + number_text(out.refined.a0) +
         "); the views may not constrain the model");
  return out;
}

}  // namespace c3reg
