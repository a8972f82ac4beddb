// Edge features of a depth frame: far-fill and clamp, log, Sobel, Canny, mask, normalized Gaussian blur.
#include "c3reg/edges.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "c3reg/error.h"

namespace c3reg {
namespace {

// Per-thread buffers, kept across calls so the hot loop allocates nothing once the size is known.
struct EdgeScratch {
  cv::Mat canny_input;  // CV_32F: clamped (log) depth
  cv::Mat derivative;   // CV_32F: one Sobel derivative at a time, before quantization
  cv::Mat dx, dy;       // CV_16S counts for cv::Canny
  cv::Mat kernel_peak_one;  // CV_32F row kernel exp(-i²/2σ²): its centre is 1, folding the peak scale into it
  cv::Mat kernel_unit_sum;  // CV_32F column kernel, sums to 1
  double kernel_sigma = -1;
};

EdgeScratch& scratch() {
  thread_local EdgeScratch s;
  return s;
}

// Separable Gaussian whose 2-D kernel sums to 1, times 1/w0 (w0 its centre weight, ≈ 1/(sqrt(2π)σ)): a straight
// one-pixel line then blurs to exactly exp(-d²/2σ²) at distance d, i.e. peaks at 1.
void make_blur_kernels(double sigma_px, EdgeScratch* s) {
  if (s->kernel_sigma == sigma_px) return;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma_px));
  s->kernel_peak_one.create(2 * radius + 1, 1, CV_32F);
  s->kernel_unit_sum.create(2 * radius + 1, 1, CV_32F);
  double sum = 0;
  for (int i = -radius; i <= radius; ++i) sum += std::exp(-0.5 * i * i / (sigma_px * sigma_px));
  for (int i = -radius; i <= radius; ++i) {
    const double w = std::exp(-0.5 * i * i / (sigma_px * sigma_px));
    s->kernel_peak_one.at<float>(i + radius) = static_cast<float>(w);
    s->kernel_unit_sum.at<float>(i + radius) = static_cast<float>(w / sum);
  }
  s->kernel_sigma = sigma_px;
}

// No hit (0, negative or NaN) is far; everything lies in [kEdgeMinDepthMm, max_depth_mm] so the log is finite.
void far_fill_and_clamp(const cv::Mat& depth_mm, float max_depth_mm, cv::Mat* out) {
  out->create(depth_mm.size(), CV_32F);
  const float min_depth = static_cast<float>(kEdgeMinDepthMm);
  for (int y = 0; y < depth_mm.rows; ++y) {
    const float* src = depth_mm.ptr<float>(y);
    float* dst = out->ptr<float>(y);
    for (int x = 0; x < depth_mm.cols; ++x) {
      const float d = src[x];
      dst[x] = d > 0 ? std::min(std::max(d, min_depth), max_depth_mm) : max_depth_mm;
    }
  }
}

// Canny writes 0/255 everywhere; keep 1 only where the pixel counts.
void binarize_inside(const cv::Mat& valid, cv::Mat* edges) {
  const int rows = edges->rows, cols = edges->cols;  // hoisted: writes through uchar* could alias them
  for (int y = 0; y < rows; ++y) {
    uchar* e = edges->ptr<uchar>(y);
    const uchar* v = valid.ptr<uchar>(y);
    for (int x = 0; x < cols; ++x) e[x] = (e[x] != 0) & (v[x] != 0);
  }
}

// Overlapping blurred edges add up above 1; clamp, and zero outside valid so every feature obeys the mask.
void clamp_inside(const cv::Mat& valid, cv::Mat* blurred) {
  for (int y = 0; y < blurred->rows; ++y) {
    float* b = blurred->ptr<float>(y);
    const uchar* v = valid.ptr<uchar>(y);
    for (int x = 0; x < blurred->cols; ++x) b[x] = v[x] ? std::min(b[x], 1.0f) : 0.0f;
  }
}

// The normalized Gaussian of out->edges (0/1 inside valid) into out->blurred_edges: what every domain shares.
void blur_edges(const cv::Mat& valid, const EdgeSettings& settings, KeyframeFeatures* out) {
  if (settings.sigma_px == 0) {
    out->edges.convertTo(out->blurred_edges, CV_32F);
    return;
  }
  EdgeScratch& s = scratch();
  make_blur_kernels(settings.sigma_px, &s);
  // Zero beyond the image: an edge near the border must not be mirrored into a second one.
  cv::sepFilter2D(out->edges, out->blurred_edges, CV_32F, s.kernel_peak_one, s.kernel_unit_sum, cv::Point(-1, -1),
                  0, cv::BORDER_CONSTANT);
  clamp_inside(valid, &out->blurred_edges);
}

// Sobel, Canny, mask and blur of the per-thread scratch's canny_input, the part the depth and colour domains share.
void edges_of_canny_input(const cv::Mat& valid, const EdgeSettings& settings, double canny_low, double canny_high,
                          unsigned needs, KeyframeFeatures* out) {
  EdgeScratch& s = scratch();

  // Sobel normalized so a unit-slope ramp reads 1 (1/8, 1/128, 1/2048 for apertures 3, 5, 7), times the gain.
  const double sobel_to_counts = kCannyCountsPerUnit / std::ldexp(1.0, 2 * settings.aperture - 3);
  cv::Sobel(s.canny_input, s.derivative, CV_32F, 1, 0, settings.aperture, sobel_to_counts, 0, cv::BORDER_REFLECT_101);
  s.derivative.convertTo(s.dx, CV_16S);  // rounds and saturates
  cv::Sobel(s.canny_input, s.derivative, CV_32F, 0, 1, settings.aperture, sobel_to_counts, 0, cv::BORDER_REFLECT_101);
  s.derivative.convertTo(s.dy, CV_16S);
  cv::Canny(s.dx, s.dy, out->edges, canny_low * kCannyCountsPerUnit,
            canny_high * kCannyCountsPerUnit, settings.l2_gradient);
  binarize_inside(valid, &out->edges);
  if (needs & kNeedBlurredEdges) blur_edges(valid, settings, out);
}

// The checks every compute_*_features makes of its inputs: the settings, a CV_32F image, and a CV_8U valid mask of
// the image's size. `function`, `image_name` and `size_of` name them in the error ("depth_mm", "the depth's").
void check_feature_inputs(const char* function, const char* image_name, const char* size_of, const cv::Mat& image,
                          const cv::Mat& valid, const EdgeSettings& settings) {
  validate_edge_settings(settings);
  if (image.empty() || image.type() != CV_32FC1)
    throw Error(std::string(function) + ": " + image_name + " must be CV_32F");
  if (valid.type() != CV_8UC1 || valid.size() != image.size())
    throw Error(std::string(function) + ": valid must be CV_8U of " + size_of + " size (" +
                std::to_string(image.cols) + "x" + std::to_string(image.rows) + ")");
}

}  // namespace

void validate_edge_settings(const EdgeSettings& s) {
  auto bad = [](const std::string& what) { throw Error("edge settings: " + what); };
  // Wider blurs fill a stage's image (42 px wide at scale 1/8 of a 338 px frame) and make every pose score the same.
  if (!(s.sigma_px >= 0 && s.sigma_px <= 10))
    bad("sigma_px = " + std::to_string(s.sigma_px) + ": must be in [0, 10]");
  if (!(s.canny_low >= 0)) bad("canny_low = " + std::to_string(s.canny_low) + ": must be >= 0");
  if (!(s.canny_high >= s.canny_low))
    bad("canny_high = " + std::to_string(s.canny_high) + ": must be >= canny_low (" + std::to_string(s.canny_low) +
        ")");
  if (s.aperture != 3 && s.aperture != 5 && s.aperture != 7)
    bad("aperture = " + std::to_string(s.aperture) + ": must be 3, 5 or 7");
  if (!(s.max_depth_mm > kEdgeMinDepthMm))
    bad("max_depth_mm = " + std::to_string(s.max_depth_mm) + ": must be > " + std::to_string(kEdgeMinDepthMm));
  if (!(s.intensity_canny_low >= 0))
    bad("intensity_canny_low = " + std::to_string(s.intensity_canny_low) + ": must be >= 0");
  if (!(s.intensity_canny_high >= s.intensity_canny_low))
    bad("intensity_canny_high = " + std::to_string(s.intensity_canny_high) + ": must be >= intensity_canny_low (" +
        std::to_string(s.intensity_canny_low) + ")");
  if (s.border_erosion_px < 0) bad("border_erosion_px = " + std::to_string(s.border_erosion_px) + ": must be >= 0");
}

void compute_edge_features(const cv::Mat& depth_mm, const cv::Mat& valid, const EdgeSettings& settings,
                           unsigned needs, KeyframeFeatures* out) {
  check_feature_inputs("compute_edge_features", "depth_mm", "the depth's", depth_mm, valid, settings);
  out->valid = valid;
  if (needs & kNeedDepth) out->depth_mm = depth_mm;
  if (!(needs & (kNeedEdges | kNeedBlurredEdges))) return;

  EdgeScratch& s = scratch();
  far_fill_and_clamp(depth_mm, static_cast<float>(settings.max_depth_mm), &s.canny_input);
  if (settings.log_depth) cv::log(s.canny_input, s.canny_input);
  edges_of_canny_input(valid, settings, settings.canny_low, settings.canny_high, needs, out);
}

void compute_intensity_edge_features(const cv::Mat& intensity, const cv::Mat& valid, const EdgeSettings& settings,
                                     unsigned needs, KeyframeFeatures* out) {
  check_feature_inputs("compute_intensity_edge_features", "intensity", "the image's", intensity, valid, settings);
  out->valid = valid;
  if (!(needs & (kNeedEdges | kNeedBlurredEdges))) return;
  EdgeScratch& s = scratch();
  cv::max(intensity, kEdgeMinIntensity, s.canny_input);
  cv::log(s.canny_input, s.canny_input);
  edges_of_canny_input(valid, settings, settings.intensity_canny_low, settings.intensity_canny_high, needs, out);
}

void compute_edge_map_features(const cv::Mat& edge_map, const cv::Mat& valid, const EdgeSettings& settings,
                               unsigned needs, KeyframeFeatures* out) {
  check_feature_inputs("compute_edge_map_features", "edge_map", "the edge map's", edge_map, valid, settings);
  out->valid = valid;
  if (!(needs & (kNeedEdges | kNeedBlurredEdges))) return;
  cv::compare(edge_map, 0, out->edges, cv::CMP_GT);  // 0/255, as Canny writes
  binarize_inside(valid, &out->edges);
  if (needs & kNeedBlurredEdges) blur_edges(valid, settings, out);
}

cv::Mat make_valid_mask(const cv::Mat& scope_mask, int erosion_px) {
  if (scope_mask.empty() || scope_mask.type() != CV_8UC1) throw Error("make_valid_mask: scope mask must be CV_8U");
  if (erosion_px < 0) throw Error("make_valid_mask: erosion_px = " + std::to_string(erosion_px) + ": must be >= 0");
  cv::Mat valid = scope_mask != 0;  // 0/255
  if (erosion_px > 0) {
    const int size = 2 * erosion_px + 1;
    const cv::Mat disc = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(size, size));
    // The default border value of erode is "no erosion from outside", as the header promises.
    cv::erode(valid, valid, disc);
  }
  valid /= 255;
  return valid;
}

}  // namespace c3reg
