// Depth-domain losses: one conditioning step (no hit -> far), then a single pass over the valid pixels.
#include "depth_losses.h"

#include <opencv2/imgproc.hpp>

#include "c3reg/loss_util.h"

namespace c3reg {

const cv::Mat& DepthLossBase::conditioned(const cv::Mat& depth_mm, int slot, const char* what) const {
  if (depth_mm.empty() || depth_mm.type() != CV_32FC1)
    throw Error(std::string(what) + ": depth_mm must be a computed CV_32F image");
  thread_local cv::Mat buffers[2];
  cv::Mat& out = buffers[slot];
  out.create(depth_mm.size(), CV_32F);
  const float far = static_cast<float>(no_hit_depth_mm_);
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* in = depth_mm.ptr<float>(y);
    float* o = out.ptr<float>(y);
    for (int x = 0; x < depth_mm.cols; ++x) o[x] = in[x] > 0.f ? std::min(in[x], far) : far;  // NaN -> far too
  }
  return out;
}

double DepthL1Loss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  const cv::Mat& r = conditioned(rendered.depth_mm, 0, "depth_l1 (rendered)");
  const cv::Mat& t = conditioned(target.depth_mm, 1, "depth_l1 (target)");
  loss_util::check_pair(r, t, rendered.valid, target.valid, "depth_l1: depth_mm");
  const auto sum = loss_util::accumulate_valid<loss_util::AbsDiffSum>(r, t, rendered.valid, target.valid);
  return sum.n > 0 ? sum.s / sum.n : no_hit_depth_mm_;  // nothing valid: as far off as it gets
}

double DepthL2Loss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  const cv::Mat& r = conditioned(rendered.depth_mm, 0, "depth_l2 (rendered)");
  const cv::Mat& t = conditioned(target.depth_mm, 1, "depth_l2 (target)");
  loss_util::check_pair(r, t, rendered.valid, target.valid, "depth_l2: depth_mm");
  const auto sum = loss_util::accumulate_valid<loss_util::SquareDiffSum>(r, t, rendered.valid, target.valid);
  return sum.n > 0 ? sum.s / sum.n : no_hit_depth_mm_ * no_hit_depth_mm_;
}

double DepthNccLoss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  const cv::Mat& r = conditioned(rendered.depth_mm, 0, "depth_ncc (rendered)");
  const cv::Mat& t = conditioned(target.depth_mm, 1, "depth_ncc (target)");
  loss_util::check_pair(r, t, rendered.valid, target.valid, "depth_ncc: depth_mm");
  return 1.0 - loss_util::ncc(loss_util::accumulate_valid<loss_util::PairMoments>(r, t, rendered.valid, target.valid));
}

double DepthGcLoss::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  const cv::Mat& r = conditioned(rendered.depth_mm, 0, "depth_gc (rendered)");
  const cv::Mat& t = conditioned(target.depth_mm, 1, "depth_gc (target)");
  loss_util::check_pair(r, t, rendered.valid, target.valid, "depth_gc: depth_mm");
  // A derivative at a pixel reads its 3x3 neighbourhood, so only pixels whose neighbourhood is valid count: the
  // loss then never sees depth outside the valid region (the image border replicates, which is no discontinuity).
  thread_local cv::Mat both, inner, rx, ry, tx, ty;
  cv::bitwise_and(rendered.valid, target.valid, both);
  cv::erode(both, inner, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  cv::Sobel(r, rx, CV_32F, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(r, ry, CV_32F, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(t, tx, CV_32F, 1, 0, 3, 1, 0, cv::BORDER_REPLICATE);
  cv::Sobel(t, ty, CV_32F, 0, 1, 3, 1, 0, cv::BORDER_REPLICATE);
  const double gc_x = loss_util::ncc(loss_util::accumulate_valid<loss_util::PairMoments>(rx, tx, inner, inner));
  const double gc_y = loss_util::ncc(loss_util::accumulate_valid<loss_util::PairMoments>(ry, ty, inner, inner));
  return 1.0 - 0.5 * (gc_x + gc_y);
}

}  // namespace c3reg
