// Depth-domain losses: one conditioning step (no hit -> far), then a single pass over the valid pixels.
#include "depth_losses.h"

#include <opencv2/imgproc.hpp>

#include "c3reg/loss_util.h"

namespace c3reg {

namespace {

void condition(const cv::Mat& depth_mm, float far, const char* name, const char* which, cv::Mat* out) {
  if (depth_mm.empty() || depth_mm.type() != CV_32FC1)
    throw Error(std::string(name) + " (" + which + "): depth_mm must be a computed CV_32F image");
  out->create(depth_mm.size(), CV_32F);
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* in = depth_mm.ptr<float>(y);
    float* o = out->ptr<float>(y);
    for (int x = 0; x < depth_mm.cols; ++x) o[x] = in[x] > 0.f ? std::min(in[x], far) : far;  // NaN -> far too
  }
}

}  // namespace

double DepthLossBase::cost(const KeyframeFeatures& rendered, const KeyframeFeatures& target) const {
  thread_local cv::Mat r, t;
  const float far = static_cast<float>(no_hit_depth_mm_);
  condition(rendered.depth_mm, far, name_, "rendered", &r);
  condition(target.depth_mm, far, name_, "target", &t);
  loss_util::check_pair(r, t, rendered.valid, target.valid, check_what_.c_str());
  return compare(r, t, rendered.valid, target.valid);
}

double DepthL1Loss::compare(const cv::Mat& r, const cv::Mat& t, const cv::Mat& vr, const cv::Mat& vt) const {
  const auto sum = loss_util::accumulate_valid<loss_util::AbsDiffSum>(r, t, vr, vt);
  return sum.n > 0 ? sum.s / sum.n : no_hit_depth_mm_;  // nothing valid: as far off as it gets
}

double DepthL2Loss::compare(const cv::Mat& r, const cv::Mat& t, const cv::Mat& vr, const cv::Mat& vt) const {
  const auto sum = loss_util::accumulate_valid<loss_util::SquareDiffSum>(r, t, vr, vt);
  return sum.n > 0 ? sum.s / sum.n : no_hit_depth_mm_ * no_hit_depth_mm_;
}

double DepthNccLoss::compare(const cv::Mat& r, const cv::Mat& t, const cv::Mat& vr, const cv::Mat& vt) const {
  return 1.0 - loss_util::ncc(loss_util::accumulate_valid<loss_util::PairMoments>(r, t, vr, vt));
}

double DepthGcLoss::compare(const cv::Mat& r, const cv::Mat& t, const cv::Mat& vr, const cv::Mat& vt) const {
  // A derivative at a pixel reads its 3x3 neighbourhood, so only pixels whose neighbourhood is valid count: the
  // loss then never sees depth outside the valid region (the image border replicates, which is no discontinuity).
  thread_local cv::Mat both, inner, rx, ry, tx, ty;
  cv::bitwise_and(vr, vt, both);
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
