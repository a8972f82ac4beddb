// D-optimal keyframes (see the header). The determinant, not the trace: a set of frames that all see the same ring
// has a large trace and a near-zero determinant, since the roll is left unconstrained however many edges there are.
#include "c3reg/keyframe_selection.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <opencv2/imgproc.hpp>

#include "c3reg/error.h"

namespace c3reg {

Eigen::Matrix4d edge_information(const cv::Mat& edges, const cv::Mat& valid) {
  if (edges.type() != CV_32F) fail("edge_information: the edge image must be CV_32F");
  if (!valid.empty() && (valid.size() != edges.size() || valid.type() != CV_8U))
    fail("edge_information: the valid mask must be CV_8U of the edge image's size");
  cv::Mat gx, gy;
  // Sobel's 3x3 kernel sums to 8 times the central difference; 1/8 makes g the per-pixel slope.
  cv::Sobel(edges, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(edges, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  const double cx = 0.5 * (edges.cols - 1), cy = 0.5 * (edges.rows - 1);
  const double half_diagonal = std::max(0.5 * std::hypot(edges.cols, edges.rows), 1.0);
  Eigen::Matrix4d info = Eigen::Matrix4d::Zero();
  for (int v = 0; v < edges.rows; ++v) {
    const float* gxr = gx.ptr<float>(v);
    const float* gyr = gy.ptr<float>(v);
    const unsigned char* ok = valid.empty() ? nullptr : valid.ptr<unsigned char>(v);
    const double y = (v - cy) / half_diagonal;
    Eigen::Matrix4d row = Eigen::Matrix4d::Zero();
    for (int u = 0; u < edges.cols; ++u) {
      if (ok && !ok[u]) continue;
      const double a = gxr[u], b = gyr[u];
      if (a == 0 && b == 0) continue;
      const double x = (u - cx) / half_diagonal;
      const Eigen::Vector4d J(a, b, half_diagonal * (-a * y + b * x), half_diagonal * (a * x + b * y));
      row.noalias() += J * J.transpose();
    }
    info += row;
  }
  return info;
}

namespace {

double log_det(const Eigen::Matrix4d& m) {
  const Eigen::LLT<Eigen::Matrix4d> llt(m);
  if (llt.info() != Eigen::Success) return -std::numeric_limits<double>::infinity();
  double sum = 0;
  for (int i = 0; i < 4; ++i) sum += 2 * std::log(llt.matrixL()(i, i));
  return sum;
}

}  // namespace

KeyframeSelection select_keyframes_by_information(int num_frames, int K, int candidates_per_window,
                                                  const std::function<Eigen::Matrix4d(int frame)>& information) {
  if (K < 1) fail("keyframes.K = " + std::to_string(K) + ": must be at least 1");
  if (candidates_per_window < 1)
    fail("keyframes.candidates_per_window = " + std::to_string(candidates_per_window) + ": must be at least 1");
  if (K > num_frames)
    fail("keyframes.K = " + std::to_string(K) + " is more than the " + std::to_string(num_frames) + " frames");
  const double window = static_cast<double>(num_frames) / K;
  std::vector<std::vector<int>> windows(K);
  for (int k = 0; k < K; ++k) {
    const int first = static_cast<int>(std::lround(k * window));
    const int last = static_cast<int>(std::lround((k + 1) * window)) - 1;
    const int margin = (last - first + 1) / 8;
    const int lo = first + margin, hi = last - margin;
    const int span = hi - lo + 1;
    std::vector<int>& w = windows[k];
    if (candidates_per_window >= span) {
      for (int f = lo; f <= hi; ++f) w.push_back(f);
    } else if (candidates_per_window == 1) {
      w.push_back((lo + hi) / 2);
    } else {
      for (int i = 0; i < candidates_per_window; ++i) {
        const double step = static_cast<double>(hi - lo) / (candidates_per_window - 1);
        const int f = lo + static_cast<int>(std::lround(i * step));
        if (w.empty() || w.back() != f) w.push_back(f);
      }
    }
  }
  std::vector<std::vector<Eigen::Matrix4d>> info(K);
  double trace_sum = 0;
  int count = 0;
  KeyframeSelection out;
  for (int k = 0; k < K; ++k)
    for (int f : windows[k]) {
      info[k].push_back(information(f));
      trace_sum += info[k].back().trace();
      ++count;
      out.candidates.push_back(f);
    }
  // A ridge of a millionth of the mean per-axis information, so that sets without some direction still compare
  // (more information in the others wins) instead of all reading -inf.
  const Eigen::Matrix4d ridge = Eigen::Matrix4d::Identity() * std::max(1e-6 * trace_sum / (4.0 * count), 1e-12);

  std::vector<int> chosen(K, 0);
  for (int k = 0; k < K; ++k) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < info[k].size(); ++i) {
      const double score = log_det(info[k][i] + ridge);
      if (score > best) { best = score; chosen[k] = static_cast<int>(i); }
    }
  }
  auto total = [&]() {
    Eigen::Matrix4d sum = ridge;
    for (int k = 0; k < K; ++k) sum += info[k][chosen[k]];
    return sum;
  };
  // Coordinate ascent: each pass can only raise log det, and there are finitely many sets, so it ends; the cap is
  // a guard, never reached in practice.
  for (int pass = 0; pass < 100; ++pass) {
    bool changed = false;
    for (int k = 0; k < K; ++k) {
      const Eigen::Matrix4d others = total() - info[k][chosen[k]];
      double best = log_det(others + info[k][chosen[k]]);
      for (std::size_t i = 0; i < info[k].size(); ++i) {
        const double score = log_det(others + info[k][i]);
        if (score > best + 1e-12 * std::abs(best)) { best = score; chosen[k] = static_cast<int>(i); changed = true; }
      }
    }
    if (!changed) break;
  }
  for (int k = 0; k < K; ++k) out.frames.push_back(windows[k][chosen[k]]);
  out.log_det_information = log_det(total());
  return out;
}

}  // namespace c3reg
