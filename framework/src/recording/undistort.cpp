// The omni -> pinhole remap table and its resampling of each image kind (RGB, masks, depth, normals, flow).
#include "c3reg/recording/undistort.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>
#include <opencv2/imgproc.hpp>

#include "c3reg/error.h"
#include "c3reg/parallel_for.h"

namespace c3reg {

namespace {

constexpr double kPi = 3.14159265358979323846;

// The 2x2 block of source pixels around (x, y) and the bilinear weights; false where the block leaves the image.
struct Block {
  int x0, y0;
  double ax, ay;
  template <class T>
  T blend(const T& v00, const T& v01, const T& v10, const T& v11) const {
    return (1 - ay) * ((1 - ax) * v00 + ax * v01) + ay * ((1 - ax) * v10 + ax * v11);
  }
};
bool block_at(const cv::Mat& image, double x, double y, Block* b) {
  b->x0 = static_cast<int>(std::floor(x));
  b->y0 = static_cast<int>(std::floor(y));
  b->ax = x - b->x0;
  b->ay = y - b->y0;
  return b->x0 >= 0 && b->y0 >= 0 && b->x0 + 1 < image.cols && b->y0 + 1 < image.rows;
}

}  // namespace

PinholeIntrinsics PinholeIntrinsics::from_horizontal_fov(double fov_deg, int width_px, int height_px) {
  if (!(fov_deg > 0 && fov_deg < 180))
    fail("pinhole field of view " + number_text(fov_deg) + " deg: must be in (0, 180) degrees (horizontal, full width)");
  if (width_px <= 0 || height_px <= 0)
    fail("pinhole size " + std::to_string(width_px) + "x" + std::to_string(height_px) + ": must be positive");
  PinholeIntrinsics p;
  p.width_px = width_px;
  p.height_px = height_px;
  p.fx = p.fy = 0.5 * width_px / std::tan(0.5 * fov_deg * kPi / 180);
  p.cx = 0.5 * (width_px - 1);
  p.cy = 0.5 * (height_px - 1);
  return p;
}

Eigen::Vector3d PinholeIntrinsics::ray(const Eigen::Vector2d& pixel) const {
  return Eigen::Vector3d((pixel.x() - cx) / fx, (pixel.y() - cy) / fy, 1).normalized();
}

bool PinholeIntrinsics::project(const Eigen::Vector3d& p, Eigen::Vector2d* pixel) const {
  if (!(p.z() > 0)) return false;
  *pixel = Eigen::Vector2d(fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy);
  return true;
}

UndistortMap::UndistortMap(std::shared_ptr<const CameraModel> omni, const cv::Mat& source_mask,
                           const PinholeIntrinsics& pinhole)
    : omni_(std::move(omni)), pinhole_(pinhole) {
  const int W = omni_->width_px(), H = omni_->height_px();
  if (!source_mask.empty() && (source_mask.cols != W || source_mask.rows != H || source_mask.type() != CV_8U))
    fail("undistort: the source mask must be CV_8U " + std::to_string(W) + "x" + std::to_string(H) + ", got " +
         std::to_string(source_mask.cols) + "x" + std::to_string(source_mask.rows));
  const int w = pinhole_.width_px, h = pinhole_.height_px;
  map_x_.create(h, w, CV_32F);
  map_y_.create(h, w, CV_32F);
  valid_ = cv::Mat::zeros(h, w, CV_8U);
  nearest_.assign(static_cast<std::size_t>(w) * h, -1);
  // Rows through parallel_for, here and below: the cameras are plugins, and an exception one throws must not leave
  // an OpenMP region.
  parallel_for(h, omp_get_max_threads(), [&](int v) {
    for (int u = 0; u < w; ++u) {
      Eigen::Vector2d q;
      // Invalid pixels point far outside the source, so cv::remap's constant border makes them 0 as well.
      float qx = -1e6f, qy = -1e6f;
      if (omni_->project(pinhole_.ray(Eigen::Vector2d(u, v)), &q)) {
        const long iu = std::lround(q.x()), iv = std::lround(q.y());
        if (iu >= 0 && iu < W && iv >= 0 && iv < H && (source_mask.empty() || source_mask.at<uint8_t>(iv, iu))) {
          qx = static_cast<float>(q.x());
          qy = static_cast<float>(q.y());
          valid_.at<uint8_t>(v, u) = 255;
          nearest_[static_cast<std::size_t>(v) * w + u] = static_cast<int>(iv * W + iu);
        }
      }
      map_x_.at<float>(v, u) = qx;
      map_y_.at<float>(v, u) = qy;
    }
  });
}

cv::Mat UndistortMap::linear(const cv::Mat& image) const {
  if (image.cols != omni_->width_px() || image.rows != omni_->height_px())
    fail("undistort: image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", expected " +
         std::to_string(omni_->width_px()) + "x" + std::to_string(omni_->height_px()));
  // cv::remap interpolates at 1/32 px steps: far below what an 8-bit frame can show. At the mask's edge the blend
  // takes in some of the border's black, as the frame's own pixels there do.
  cv::Mat out;
  cv::remap(image, out, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar::all(0));
  out.setTo(cv::Scalar::all(0), valid_ == 0);
  return out;
}

cv::Mat UndistortMap::nearest(const cv::Mat& image) const {
  if (image.cols != omni_->width_px() || image.rows != omni_->height_px())
    fail("undistort: image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", expected " +
         std::to_string(omni_->width_px()) + "x" + std::to_string(omni_->height_px()));
  const cv::Mat source = image.isContinuous() ? image : image.clone();  // nearest_ holds row-major indices
  cv::Mat out = cv::Mat::zeros(pinhole_.height_px, pinhole_.width_px, source.type());
  const std::size_t bytes = source.elemSize();
  const uint8_t* src = source.ptr<uint8_t>();
  uint8_t* dst = out.ptr<uint8_t>();
  for (std::size_t i = 0; i < nearest_.size(); ++i)
    if (nearest_[i] >= 0) std::memcpy(dst + i * bytes, src + static_cast<std::size_t>(nearest_[i]) * bytes, bytes);
  return out;
}

cv::Mat UndistortMap::mask(const cv::Mat& mask_u8) const {
  if (mask_u8.type() != CV_8U) fail("undistort: a mask or occlusion image must be 8-bit single-channel");
  cv::Mat out = nearest(mask_u8);
  return (out != 0) & valid_;
}

// Depth is resampled, not recomputed: C3VD's depth is z-depth, the point's coordinate along the optical axis, and
// the pinhole camera has the omni camera's centre and axes, so a point has the same z in both. Bilinear only where
// the four neighbours all have depth and agree to within edge_fraction: across an occluding edge, interpolation
// would invent points between the fold and the wall behind it ("flying pixels"); there the nearest value is kept.
// A jump below edge_fraction is blended, which errs by at most that jump, as the nearest value on the wrong side
// would; 5 % leaves oblique walls at the image's periphery (about 1 mm per pixel at a quarter of C3VD's size)
// smooth, while a fold stands millimetres to centimetres in front of the wall it hides.
cv::Mat UndistortMap::depth(const cv::Mat& depth_mm, double edge_fraction) const {
  if (depth_mm.type() != CV_32F) fail("undistort: depth must be CV_32F mm");
  cv::Mat out = nearest(depth_mm);
#pragma omp parallel for schedule(static)
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      Block b;
      if (!valid_.at<uint8_t>(v, u) || !block_at(depth_mm, map_x_.at<float>(v, u), map_y_.at<float>(v, u), &b)) continue;
      const double d00 = depth_mm.at<float>(b.y0, b.x0), d01 = depth_mm.at<float>(b.y0, b.x0 + 1);
      const double d10 = depth_mm.at<float>(b.y0 + 1, b.x0), d11 = depth_mm.at<float>(b.y0 + 1, b.x0 + 1);
      const double lo = std::min({d00, d01, d10, d11}), hi = std::max({d00, d01, d10, d11});
      if (lo > 0 && hi - lo <= edge_fraction * lo) out.at<float>(v, u) = static_cast<float>(b.blend(d00, d01, d10, d11));
    }
  return out;
}

// C3VD's flow maps a current-frame pixel q to q + flow(q) in the previous frame. For pinhole pixel p the omni pixel
// is q = table(p); q' = q + flow(q) is the omni pixel of the same surface point in the previous camera, and the
// pinhole camera sees that ray at p'; the pinhole flow is p' - p. flow(q) is bilinear where the four neighbours
// have values within edge_px of each other, else the nearest: flow jumps at occluding edges, and a blend there
// would move a point by neither side's motion. A p' outside the pinhole image or its mask has no value, as rendergt
// marks a point outside the previous image.
cv::Mat UndistortMap::flow(const cv::Mat& flow_px, double edge_px) const {
  if (flow_px.type() != CV_32FC2) fail("undistort: flow must be CV_32FC2 (dx, dy) px");
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat sampled = nearest(flow_px);
  cv::Mat out(sampled.size(), CV_32FC2, cv::Scalar::all(nan));
  const int w = pinhole_.width_px, h = pinhole_.height_px;
  parallel_for(h, omp_get_max_threads(), [&](int v) {
    for (int u = 0; u < w; ++u) {
      if (!valid_.at<uint8_t>(v, u)) continue;
      const Eigen::Vector2d q(map_x_.at<float>(v, u), map_y_.at<float>(v, u));
      const cv::Vec2f n = sampled.at<cv::Vec2f>(v, u);
      Eigen::Vector2d f(n[0], n[1]);
      if (!f.allFinite()) continue;
      Block b;
      if (block_at(flow_px, q.x(), q.y(), &b)) {
        Eigen::Vector2d corner[4];
        bool smooth = true;
        for (int k = 0; k < 4; ++k) {
          const cv::Vec2f c = flow_px.at<cv::Vec2f>(b.y0 + k / 2, b.x0 + k % 2);
          corner[k] = Eigen::Vector2d(c[0], c[1]);
          smooth = smooth && corner[k].allFinite() && (corner[k] - f).lpNorm<Eigen::Infinity>() <= edge_px;
        }
        if (smooth) f = b.blend(corner[0], corner[1], corner[2], corner[3]);
      }
      Eigen::Vector3d ray;
      Eigen::Vector2d p_previous;
      if (!omni_->unproject(q + f, &ray) || !pinhole_.project(ray, &p_previous)) continue;
      const long iu = std::lround(p_previous.x()), iv = std::lround(p_previous.y());
      if (iu < 0 || iu >= w || iv < 0 || iv >= h || !valid_.at<uint8_t>(iv, iu)) continue;
      out.at<cv::Vec2f>(v, u) = cv::Vec2f(static_cast<float>(p_previous.x() - u), static_cast<float>(p_previous.y() - v));
    }
  });
  return out;
}

double UndistortMap::max_round_trip_error_px() const {
  std::vector<double> row_worst(static_cast<std::size_t>(pinhole_.height_px), 0.0);
  parallel_for(pinhole_.height_px, omp_get_max_threads(), [&](int v) {
    double& worst = row_worst[static_cast<std::size_t>(v)];
    for (int u = 0; u < pinhole_.width_px; ++u) {
      if (!valid_.at<uint8_t>(v, u)) continue;
      Eigen::Vector3d ray;
      Eigen::Vector2d back;
      const Eigen::Vector2d q(map_x_.at<float>(v, u), map_y_.at<float>(v, u));
      if (!omni_->unproject(q, &ray) || !pinhole_.project(ray, &back)) {
        worst = std::numeric_limits<double>::infinity();
        continue;
      }
      worst = std::max(worst, (back - Eigen::Vector2d(u, v)).norm());
    }
  });
  return row_worst.empty() ? 0.0 : *std::max_element(row_worst.begin(), row_worst.end());
}

}  // namespace c3reg
