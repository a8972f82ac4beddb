// The block jackknife of the registered transform (see the header for the method and why).
#include "c3reg/quality/uncertainty.h"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "c3reg/error.h"
#include "c3reg/parallel_for.h"

namespace c3reg {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The central-difference stencil: the centre, ±h along each axis, and the four (±, ±) corners of each pair.
struct Stencil {
  std::vector<TransformParams> points;
  int plus(int i) const { return 1 + 2 * i; }
  int minus(int i) const { return 2 + 2 * i; }
  int corner(int i, int j, int si, int sj) const {  // i < j; si, sj in {0: +, 1: −}
    int pair = 0;
    for (int a = 0; a < i; ++a) pair += 5 - a;
    pair += j - i - 1;
    return 13 + 4 * pair + 2 * si + sj;
  }
};

Stencil make_stencil(const TransformParams& h) {
  Stencil s;
  s.points.assign(13 + 4 * 15, TransformParams::Zero());
  for (int i = 0; i < 6; ++i) {
    s.points[s.plus(i)][i] = h[i];
    s.points[s.minus(i)][i] = -h[i];
    for (int j = i + 1; j < 6; ++j)
      for (int si = 0; si < 2; ++si)
        for (int sj = 0; sj < 2; ++sj) {
          TransformParams& p = s.points[s.corner(i, j, si, sj)];
          p[i] = si == 0 ? h[i] : -h[i];
          p[j] = sj == 0 ? h[j] : -h[j];
        }
  }
  return s;
}

// One valid mask per tile: the objective's own with that tile cleared. Tiles with no valid pixel are dropped.
std::vector<cv::Mat> tile_removed_masks(const cv::Mat& valid, int tiles) {
  std::vector<cv::Mat> out;
  for (int ty = 0; ty < tiles; ++ty)
    for (int tx = 0; tx < tiles; ++tx) {
      const int x0 = valid.cols * tx / tiles, x1 = valid.cols * (tx + 1) / tiles;
      const int y0 = valid.rows * ty / tiles, y1 = valid.rows * (ty + 1) / tiles;
      const cv::Rect tile(x0, y0, x1 - x0, y1 - y0);
      if (cv::countNonZero(valid(tile)) == 0) continue;
      cv::Mat m = valid.clone();
      m(tile).setTo(0);
      out.push_back(m);
    }
  return out;
}

}  // namespace

EdgeErrorChoice choose_edge_error_px(double configured_px, const Loss& loss, const std::string& loss_name) {
  if (configured_px > 0) return {configured_px, "config"};
  const double calibrated = loss.calibrated_edge_error_px();
  if (calibrated > 0) return {calibrated, "loss '" + loss_name + "' (calibrated)"};
  return {kDefaultEdgeErrorPx, "default (loss '" + loss_name + "' is not calibrated)"};
}

std::vector<TransformParams> uncertainty_stencil(const TransformParams& h) { return make_stencil(h).points; }

Eigen::MatrixXd edge_information(const EdgeObjective& objective, const CameraModel& camera,
                                 const std::vector<Eigen::Isometry3d>& T_model_camera, int n, double step,
                                 const std::function<Eigen::Isometry3d(std::size_t, int, double)>& moved_camera,
                                 long* pixels) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(n, n);
  long count = 0;
  RenderResult render;
  KeyframeFeatures features;
  const RayTable& rays = objective.rays();
  std::vector<Eigen::Isometry3d> moved(2 * static_cast<std::size_t>(n));
  Eigen::VectorXd j(n);
  for (std::size_t k = 0; k < T_model_camera.size(); ++k) {
    objective.render_camera(T_model_camera[k], &render, &features);
    // Each parameter's ±step change, as a map of camera-frame points of the result: a point fixed on the model,
    // seen from the moved camera.
    for (int i = 0; i < n; ++i)
      for (int sign = 0; sign < 2; ++sign)
        moved[2 * i + sign] = moved_camera(k, i, sign == 0 ? step : -step).inverse() * T_model_camera[k];
    const cv::Mat& z = render.depth_mm;
    for (int v = 1; v + 1 < z.rows; ++v)
      for (int u = 1; u + 1 < z.cols; ++u) {
        if (!features.edges.at<uint8_t>(v, u) || !features.valid.at<uint8_t>(v, u)) continue;
        const float zc = z.at<float>(v, u), zl = z.at<float>(v, u - 1), zr = z.at<float>(v, u + 1);
        const float zu = z.at<float>(v - 1, u), zd = z.at<float>(v + 1, u);
        if (!(zc > 0 && zl > 0 && zr > 0 && zu > 0 && zd > 0)) continue;
        // Across the edge: the direction in which log depth changes fastest.
        Eigen::Vector2d normal(std::log(zr) - std::log(zl), std::log(zd) - std::log(zu));
        if (normal.norm() < 1e-12) continue;
        normal.normalize();
        const Eigen::Vector3f ray = rays.ray_camera[rays.index(u, v)];
        if (!(ray.z() > 0)) continue;
        const Eigen::Vector3d X = ray.cast<double>() * (zc / ray.z());
        bool ok = true;
        for (int i = 0; i < n && ok; ++i) {
          Eigen::Vector2d p_plus, p_minus;
          ok = camera.project(moved[2 * i] * X, &p_plus) && camera.project(moved[2 * i + 1] * X, &p_minus);
          j[i] = normal.dot(p_plus - p_minus) / (2 * step);
        }
        if (!ok) continue;
        F += j * j.transpose();
        ++count;
      }
  }
  if (count > 0) F /= static_cast<double>(count);
  if (pixels) *pixels = count;
  return F;
}

Matrix6d resolution_covariance(const EdgeObjective& objective, const CameraModel& camera,
                               const Eigen::Isometry3d& T_result, const Eigen::Vector3d& pivot_model_mm,
                               double edge_error_px) {
  const Eigen::Translation3d to_pivot(pivot_model_mm);
  const double h = 1e-4;  // rad and mm: small enough to be linear, large against rounding
  std::vector<Eigen::Isometry3d> T_model_camera;
  for (const auto& kf : objective.keyframes()) T_model_camera.push_back(T_result.inverse() * kf.T_world_camera);
  long n = 0;
  const Matrix6d F = edge_information(
      objective, camera, T_model_camera, 6, h,
      [&](std::size_t k, int i, double step) {
        TransformParams d = TransformParams::Zero();
        d[i] = step;
        return (T_result * to_pivot * transform_from_params(d) * to_pivot.inverse()).inverse() *
               objective.keyframes()[k].T_world_camera;
      },
      &n);
  if (n == 0) return Matrix6d::Constant(kInf);
  Eigen::SelfAdjointEigenSolver<Matrix6d> e(F);
  if (!(e.eigenvalues().minCoeff() > 1e-12 * e.eigenvalues().maxCoeff())) return Matrix6d::Constant(kInf);
  return edge_error_px * edge_error_px * F.inverse();
}

UncertaintyEstimate estimate_uncertainty(const EdgeObjective& objective, const CameraModel& camera,
                                         const Eigen::Isometry3d& T_result, const UncertaintySettings& settings) {
  if (settings.tiles < 2) fail("quality.uncertainty_tiles must be at least 2");
  for (int i = 0; i < 6; ++i)
    if (!(settings.step[i] > 0)) fail("internal error: uncertainty step must be positive");
  const auto& keyframes = objective.keyframes();
  const std::size_t K = keyframes.size();
  UncertaintyEstimate out;
  out.edge_error = settings.edge_error;
  // The registration's own pivot (its last stage's), so σ and evaluate's per-parameter errors share one
  // parametrization with the search.
  out.pivot_model_mm = objective.pivot_model_mm();
  const Eigen::Translation3d to_pivot(out.pivot_model_mm);

  const Stencil stencil = make_stencil(settings.step);
  const std::vector<cv::Mat> masks = tile_removed_masks(objective.valid(), settings.tiles);
  const int P = static_cast<int>(stencil.points.size()), B = static_cast<int>(masks.size());
  std::vector<std::vector<double>> full(P, std::vector<double>(K));
  std::vector<std::vector<std::vector<double>>> tile(13, std::vector<std::vector<double>>(K, std::vector<double>(B)));
  const int tasks = P * static_cast<int>(K);
  const int threads = settings.threads > 0 ? settings.threads : omp_get_max_threads();
  std::vector<RenderResult> renders(threads);
  std::vector<KeyframeFeatures> rendered(threads);
  // The renders are shared: a tile left out changes only which pixels the loss reads.
  parallel_for(tasks, threads, [&](int task) {
    const int p = task / static_cast<int>(K);
    const std::size_t k = static_cast<std::size_t>(task) % K;
    const int t = omp_get_thread_num();
    const Eigen::Isometry3d T = T_result * to_pivot * transform_from_params(stencil.points[p]) * to_pivot.inverse();
    objective.render_keyframe(T, k, &renders[t], &rendered[t]);
    const KeyframeFeatures& target = keyframes[k].target;
    full[p][k] = objective.loss().cost(rendered[t], target);
    if (p == 0 || p >= 13) return;
    KeyframeFeatures r = rendered[t], g = target;
    for (int b = 0; b < B; ++b) {
      r.valid = g.valid = masks[b];
      tile[p][k][b] = objective.loss().cost(r, g);
    }
  });
  out.evaluations = tasks;
  for (int p = 0; p < P; ++p)
    for (std::size_t k = 0; k < K; ++k)
      if (!std::isfinite(full[p][k])) fail("quality: the loss is not finite near the result (keyframe " + std::to_string(k) + ")");
  jackknife_from_losses(full, tile, settings.step, &out);
  if (!out.positive_definite) return out;
  out.covariance_resolution =
      resolution_covariance(objective, camera, T_result, out.pivot_model_mm, settings.edge_error.px);
  out.covariance += out.covariance_resolution;
  out.sigma = out.covariance.diagonal().cwiseSqrt();

  // Roll: the rotation about the mean viewing axis. For small angles the Euler angles are the rotation vector.
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  for (const auto& kf : keyframes) axis += (T_result.inverse() * kf.T_world_camera).linear().col(2);
  axis.normalize();
  out.roll_sigma_rad = std::sqrt(axis.dot(out.covariance.topLeftCorner<3, 3>() * axis));
  return out;
}

void jackknife_from_losses(const std::vector<std::vector<double>>& full,
                           const std::vector<std::vector<std::vector<double>>>& tile, const TransformParams& h,
                           UncertaintyEstimate* out) {
  const Stencil stencil = make_stencil(h);
  if (full.size() != stencil.points.size() || tile.size() < 13 || full[0].empty())
    fail("internal error: jackknife_from_losses: the losses do not fit the stencil");
  const std::size_t K = full[0].size();
  auto mean_loss = [&](int p) {
    double sum = 0;
    for (std::size_t k = 0; k < K; ++k) sum += full[p][k];
    return sum / static_cast<double>(K);
  };
  out->loss_at_result = mean_loss(0);
  // Central differences of any function of the stencil point: its gradient and hessian at the centre.
  auto differentiate = [&](const std::function<double(int)>& f, TransformParams* g, Matrix6d* H) {
    const double f0 = f(0);
    for (int i = 0; i < 6; ++i) {
      const double fp = f(stencil.plus(i)), fm = f(stencil.minus(i));
      (*g)[i] = (fp - fm) / (2 * h[i]);
      (*H)(i, i) = (fp - 2 * f0 + fm) / (h[i] * h[i]);
      for (int j = i + 1; j < 6; ++j)
        (*H)(i, j) = (*H)(j, i) = (f(stencil.corner(i, j, 0, 0)) - f(stencil.corner(i, j, 0, 1)) -
                                   f(stencil.corner(i, j, 1, 0)) + f(stencil.corner(i, j, 1, 1))) /
                                  (4 * h[i] * h[j]);
    }
  };
  differentiate(mean_loss, &out->gradient, &out->hessian);
  // Positive definite, judged on the hessian scaled to the steps (so rad and mm compare).
  const Matrix6d D = h.asDiagonal();
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(D * out->hessian * D);
  const double max_eigen = eig.eigenvalues().cwiseAbs().maxCoeff();
  out->positive_definite = max_eigen > 0 && eig.eigenvalues().minCoeff() > 1e-9 * max_eigen;
  if (!out->positive_definite) {
    out->covariance.setConstant(kInf);
    out->sigma.setConstant(kInf);
    out->newton_step.setConstant(kInf);
    out->roll_sigma_rad = kInf;
    return;
  }
  const Matrix6d H_inv = out->hessian.inverse();
  out->newton_step = -H_inv * out->gradient;

  // Leave-one-out gradients: removing tile b of keyframe k changes only keyframe k's term of the mean; the
  // leave-one-out minimum is one Newton step away, −H⁻¹·g (H of the whole loss: one tile changes it little).
  std::vector<TransformParams> shifts;
  for (std::size_t k = 0; k < K; ++k)
    for (std::size_t b = 0; b < tile[1][k].size(); ++b) {
      TransformParams g;
      for (int i = 0; i < 6; ++i) {
        const int ip = stencil.plus(i), im = stencil.minus(i);
        const double dp = tile[ip][k][b] - full[ip][k];
        const double dm = tile[im][k][b] - full[im][k];
        g[i] = out->gradient[i] + (dp - dm) / (2 * h[i]) / static_cast<double>(K);
      }
      if (g.allFinite()) shifts.push_back(-H_inv * g);
    }
  out->blocks = static_cast<int>(shifts.size());
  if (out->blocks < 2) fail("quality: too few image tiles with valid pixels for an uncertainty");
  TransformParams mean = TransformParams::Zero();
  for (const auto& s : shifts) mean += s;
  mean /= static_cast<double>(out->blocks);
  out->covariance.setZero();
  for (const auto& s : shifts) out->covariance += (s - mean) * (s - mean).transpose();
  out->covariance *= static_cast<double>(out->blocks - 1) / static_cast<double>(out->blocks);
  out->covariance_tiles = out->covariance;

  // Between keyframes: each keyframe's loss has its own minimum θ_k = θ̂ − H_k⁻¹·g_k. Modelled as the truth plus
  // an error of covariance s²·H_k⁻¹ (a keyframe whose loss is sharper knows more), the mean's minimum has
  // covariance s²·(Σ H_k)⁻¹, and Σ (θ_k − θ̂)ᵀ H_k (θ_k − θ̂) estimates s² with Σ rank(H_k) − 6 degrees of freedom.
  // A keyframe's loss may leave a direction unconstrained (a pseudo-inverse then skips it). This sees what the
  // tiles of one image share: that image's own distortion of depth, which no tile jackknife can.
  double residual = 0;
  int dof = -6;
  Matrix6d H_sum = Matrix6d::Zero();
  for (std::size_t k = 0; k < K; ++k) {
    TransformParams g_k;
    Matrix6d H_k;
    differentiate([&](int p) { return full[p][k]; }, &g_k, &H_k);
    H_sum += H_k;
    Eigen::SelfAdjointEigenSolver<Matrix6d> e(D * H_k * D);
    const double top = e.eigenvalues().cwiseAbs().maxCoeff();
    for (int i = 0; i < 6; ++i) {
      const double lambda = e.eigenvalues()[i];
      if (!(top > 0) || lambda <= 1e-6 * top) continue;
      // θ_k − θ̂ along this direction (scaled by the steps): the keyframe's Newton step less the whole loss's.
      const double offset = -e.eigenvectors().col(i).dot(D * g_k) / lambda -
                            e.eigenvectors().col(i).dot(D.inverse() * out->newton_step);
      residual += lambda * offset * offset;
      ++dof;
    }
  }
  out->keyframe_dof = dof;
  if (dof > 0) {
    const double s2 = residual / dof;
    Eigen::SelfAdjointEigenSolver<Matrix6d> e(H_sum);
    out->covariance_keyframes = e.eigenvalues().minCoeff() > 0 ? Matrix6d(s2 * H_sum.inverse())
                                                               : Matrix6d::Constant(kInf);
  } else {
    out->covariance_keyframes.setConstant(kInf);
  }
  // Both spreads are the estimator's; what is reported is the larger in every direction (their sum bounds both).
  out->covariance = dof > 0 ? Matrix6d(out->covariance_tiles + out->covariance_keyframes) : out->covariance_tiles;
  out->sigma = out->covariance.diagonal().cwiseSqrt();
}

double vertex_displacement_sigma_mm(const Mesh& mesh, const Eigen::Vector3d& pivot_model_mm, const Matrix6d& covariance) {
  if (!covariance.allFinite()) return kInf;
  if (mesh.vertices_mm.empty()) fail("internal error: vertex_displacement_sigma_mm of a mesh without vertices");
  // A vertex at r from the pivot moves by ω × r + t = J·δ, J = [−[r]×, I]; E|Jδ|² = tr(J Σ Jᵀ), averaged.
  double sum = 0;
  for (const Eigen::Vector3f& vf : mesh.vertices_mm) {
    const Eigen::Vector3d r = vf.cast<double>() - pivot_model_mm;
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() << 0, r.z(), -r.y(), -r.z(), 0, r.x(), r.y(), -r.x(), 0;
    J.rightCols<3>().setIdentity();
    sum += (J * covariance * J.transpose()).trace();
  }
  return std::sqrt(sum / static_cast<double>(mesh.vertices_mm.size()));
}

const char* transform_param_name(int i) {
  static const char* names[6] = {"alpha", "beta", "gamma", "tx", "ty", "tz"};
  return names[i];
}

const char* transform_param_unit(int i) { return i < 3 ? "deg" : "mm"; }

std::string transform_param_key(int i) { return std::string(transform_param_name(i)) + "_" + transform_param_unit(i); }

double transform_param_display(int i, double v) { return i < 3 ? v * 180.0 / M_PI : v; }

}  // namespace c3reg
