// Pixel loops shared by the losses: one pass over the pixels valid in both keyframe features, accumulating in
// double, and the normalized cross-correlation built on it (used by the edge and depth NCC losses).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/core.hpp>

#include "c3reg/error.h"

namespace c3reg {
namespace loss_util {

// Throws Error unless a and b are CV_32F of one size and both masks CV_8U of that size; `what` names the loss and
// the feature ("edge_product: blurred_edges") so a caller that forgot to fill a feature learns which.
inline void check_pair(const cv::Mat& a, const cv::Mat& b, const cv::Mat& valid_a, const cv::Mat& valid_b,
                       const char* what) {
  auto size_text = [](const cv::Mat& m) { return std::to_string(m.cols) + "x" + std::to_string(m.rows); };
  if (a.empty() || b.empty()) throw Error(std::string(what) + ": feature not computed (empty image)");
  if (a.type() != CV_32FC1 || b.type() != CV_32FC1) throw Error(std::string(what) + ": images must be CV_32F");
  if (a.size() != b.size())
    throw Error(std::string(what) + ": rendered is " + size_text(a) + " but target is " + size_text(b));
  for (const cv::Mat* m : {&valid_a, &valid_b})
    if (m->type() != CV_8UC1 || m->size() != a.size())
      throw Error(std::string(what) + ": valid mask must be CV_8U " + size_text(a));
}

// Calls acc.add(a, b) for every pixel valid in both masks (a.valid and b.valid are normally one shared Mat), in a
// single pass over rows, and returns the merged accumulator. Acc: default-constructible, add(float, float),
// merge(const Acc&). Four interleaved accumulators break the dependency chain of the double sums (about 3x faster
// for a single running sum) while keeping the order, and so the result, deterministic.
template <class Acc>
Acc accumulate_valid(const cv::Mat& a, const cv::Mat& b, const cv::Mat& valid_a, const cv::Mat& valid_b) {
  Acc acc0, acc1, acc2, acc3;
  for (int y = 0; y < a.rows; ++y) {
    const float* pa = a.ptr<float>(y);
    const float* pb = b.ptr<float>(y);
    const uchar* ma = valid_a.ptr<uchar>(y);
    const uchar* mb = valid_b.ptr<uchar>(y);
    int x = 0;
    for (; x + 4 <= a.cols; x += 4) {
      if (ma[x] && mb[x]) acc0.add(pa[x], pb[x]);
      if (ma[x + 1] && mb[x + 1]) acc1.add(pa[x + 1], pb[x + 1]);
      if (ma[x + 2] && mb[x + 2]) acc2.add(pa[x + 2], pb[x + 2]);
      if (ma[x + 3] && mb[x + 3]) acc3.add(pa[x + 3], pb[x + 3]);
    }
    for (; x < a.cols; ++x)
      if (ma[x] && mb[x]) acc0.add(pa[x], pb[x]);
  }
  acc0.merge(acc1);
  acc2.merge(acc3);
  acc0.merge(acc2);
  return acc0;
}

// Sum of a·b and the pixel count.
struct ProductSum {
  double n = 0, ab = 0;
  void add(float a, float b) {
    n += 1;
    ab += static_cast<double>(a) * b;
  }
  void merge(const ProductSum& o) {
    n += o.n;
    ab += o.ab;
  }
};

// Sum of |a - b| and the pixel count (L1 losses).
struct AbsDiffSum {
  double n = 0, s = 0;
  void add(float a, float b) {
    n += 1;
    s += std::abs(static_cast<double>(a) - b);
  }
  void merge(const AbsDiffSum& o) {
    n += o.n;
    s += o.s;
  }
};

// Sum of (a - b)^2 and the pixel count (L2 losses).
struct SquareDiffSum {
  double n = 0, s = 0;
  void add(float a, float b) {
    const double d = static_cast<double>(a) - b;
    n += 1;
    s += d * d;
  }
  void merge(const SquareDiffSum& o) {
    n += o.n;
    s += o.s;
  }
};

// First and second moments of a pair, for NCC.
struct PairMoments {
  double n = 0, a = 0, b = 0, aa = 0, bb = 0, ab = 0;
  void add(float fa, float fb) {
    const double da = fa, db = fb;
    n += 1;
    a += da;
    b += db;
    aa += da * da;
    bb += db * db;
    ab += da * db;
  }
  void merge(const PairMoments& o) {
    n += o.n;
    a += o.a;
    b += o.b;
    aa += o.aa;
    bb += o.bb;
    ab += o.ab;
  }
};

// Pearson correlation in [-1, 1]. An image that is constant over the valid pixels (std 0, e.g. no edges at all)
// correlates with nothing: NCC is undefined there and we return 0, so a 1 − NCC cost reads 1 (uninformative,
// neither rewarded nor punished). A variance counts as 0 below 1e-12 of the mean square, which is what the
// rounding of the one-pass formula leaves of a truly constant image.
inline double ncc(const PairMoments& m) {
  if (m.n < 2) return 0;
  const double mean_a = m.a / m.n, mean_b = m.b / m.n;
  const double mean_aa = m.aa / m.n, mean_bb = m.bb / m.n;
  const double var_a = mean_aa - mean_a * mean_a;
  const double var_b = mean_bb - mean_b * mean_b;
  if (!(var_a > 1e-12 * mean_aa) || !(var_b > 1e-12 * mean_bb)) return 0;
  const double cov = m.ab / m.n - mean_a * mean_b;
  return std::max(-1.0, std::min(1.0, cov / std::sqrt(var_a * var_b)));
}

}  // namespace loss_util
}  // namespace c3reg
