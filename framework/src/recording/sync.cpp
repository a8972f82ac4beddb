// Video / pose-log synchronization by correlating optical flow magnitude with camera displacement (see
// c3reg/recording/sync.h).
#include "c3reg/recording/sync.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <opencv2/imgproc.hpp>
#include <opencv2/video.hpp>

#include "c3reg/error.h"
#include "c3reg/frame_source.h"
#include "c3reg/image_io.h"
#include "c3reg/sequence_inputs.h"

namespace c3reg {
namespace {

// Fewer frame pairs than this make a correlation that any offset can reach by chance.
constexpr int kMinFramePairs = 9;

cv::Mat grey_at_width(const cv::Mat& bgr, const cv::Size& size) {
  cv::Mat grey, small;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  if (grey.size() == size) return grey;
  cv::resize(grey, small, size, 0, 0, cv::INTER_AREA);
  return small;
}

// The scope mask at the working size: only pixels wholly inside it (the resized border is grey), then eroded,
// with the image's own edge counted as outside so that an absent mask still loses the flow's border artefacts.
cv::Mat working_mask(const cv::Mat& mask_full, const cv::Size& full, const cv::Size& size, int erosion_px) {
  cv::Mat mask = mask_full.empty() ? cv::Mat(full, CV_8U, cv::Scalar(255)) : mask_full;
  if (mask.size() != size) {
    cv::resize(mask, mask, size, 0, 0, cv::INTER_AREA);
    mask = mask >= 255;
  }
  if (erosion_px > 0)
    cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * erosion_px + 1, 2 * erosion_px + 1)),
              cv::Point(-1, -1), 1, cv::BORDER_CONSTANT, cv::Scalar(0));
  return mask;
}

double mean_of(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x;
  return v.empty() ? 0 : sum / static_cast<double>(v.size());
}

double std_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double sum = 0;
  for (double x : v) sum += (x - m) * (x - m);
  return v.empty() ? 0 : std::sqrt(sum / static_cast<double>(v.size()));
}

std::string range_text(double lo, double hi) { return "[" + number_text(lo, 10) + ", " + number_text(hi, 10) + "] s"; }

// The frame-0 times at which the log covers frames 0 .. pairs, within the options' window; Error naming the log
// when there are none.
std::pair<double, double> search_range(const PoseLog& log, int pairs, double frame_rate_hz, const SyncOptions& options) {
  // Frame 0 at offset t needs the log at t .. t + pairs / fps. A nanosecond's slack keeps the last frame's time
  // inside the log despite rounding.
  const double video_s = pairs / frame_rate_hz, slack = 1e-9;
  const double cover_lo = log.first_time_s() + slack, cover_hi = log.last_time_s() - video_s - slack;
  if (cover_hi < cover_lo)
    fail(log.path() + ": the pose log spans " + range_text(log.first_time_s(), log.last_time_s()) + " (" +
         number_text(log.last_time_s() - log.first_time_s(), 6) + " s), shorter than the video's " +
         std::to_string(pairs + 1) + " frames at " + number_text(frame_rate_hz) + " Hz (" + number_text(video_s, 6) +
         " s): it covers the video at no offset");
  const double lo = std::isnan(options.min_offset_s) ? cover_lo : std::max(cover_lo, options.min_offset_s);
  const double hi = std::isnan(options.max_offset_s) ? cover_hi : std::min(cover_hi, options.max_offset_s);
  if (hi < lo)
    fail(log.path() + ": the pose log covers the video for frame-0 times in " + range_text(cover_lo, cover_hi) +
         ", none of them inside the search window " + range_text(options.min_offset_s, options.max_offset_s));
  return {lo, hi};
}

}  // namespace

double mean_flow_magnitude(const cv::Mat& grey0, const cv::Mat& grey1, const cv::Mat& mask) {
  cv::Mat flow;
  // Parameters for images of ~100-400 px: a 3-level pyramid reaches the few px/frame an endoscope moves at
  // that width; a 13 px window averages over the mucosa's texture.
  cv::calcOpticalFlowFarneback(grey0, grey1, flow, 0.5, 3, 13, 3, 5, 1.1, 0);
  cv::Mat xy[2], magnitude;
  cv::split(flow, xy);
  cv::magnitude(xy[0], xy[1], magnitude);
  return cv::mean(magnitude, mask.empty() ? cv::noArray() : mask)[0];
}

std::vector<double> video_flow_signal(const SequenceSettings& seq, int num_frames, const SyncOptions& options,
                                      int* width_px, int* height_px) {
  if (options.flow_width_px < 16) fail("sync: the flow width must be at least 16 px, not " + std::to_string(options.flow_width_px));
  if (options.mask_erosion_px < 0) fail("sync: the mask erosion must be >= 0 px");
  if (num_frames < 2) fail("sync: needs at least 2 video frames, not " + std::to_string(num_frames));
  const std::unique_ptr<FrameSource> frames = open_frame_source(seq);
  const cv::Size full = frames->frame_size();
  const int w = std::min(options.flow_width_px, full.width);  // never upsample: that only adds interpolation
  const cv::Size size(w, std::max(16, static_cast<int>(std::lround(static_cast<double>(full.height) * w / full.width))));
  const cv::Mat mask = working_mask(load_sequence_mask(seq, full.width, full.height), full, size, options.mask_erosion_px);
  if (cv::countNonZero(mask) == 0)
    fail((seq.mask_path.empty() ? frames->frame_name(0) : seq.mask_path) + ": no pixel of the scope mask is left at " +
         std::to_string(size.width) + "x" + std::to_string(size.height) + " px after eroding it by " +
         std::to_string(options.mask_erosion_px) + " px");
  if (width_px) *width_px = size.width;
  if (height_px) *height_px = size.height;

  std::vector<double> flow;
  flow.reserve(static_cast<std::size_t>(num_frames - 1));
  cv::Mat previous = grey_at_width(frames->read(0), size);
  for (int f = 1; f < num_frames; ++f) {
    cv::Mat current = grey_at_width(frames->read(f), size);
    flow.push_back(mean_flow_magnitude(previous, current, mask));
    previous = current;
  }
  return flow;
}

std::vector<double> pose_displacement_signal(const PoseLog& log, const HandEye& hand_eye, double offset_s,
                                             double frame_rate_hz, int num_pairs, double rotation_length_mm_per_rad) {
  std::vector<double> out(static_cast<std::size_t>(std::max(0, num_pairs)));
  Eigen::Isometry3d previous = camera_pose_from_robot(hand_eye, log.at(offset_s));
  for (int f = 0; f < num_pairs; ++f) {
    const Eigen::Isometry3d next = camera_pose_from_robot(hand_eye, log.at(offset_s + (f + 1) / frame_rate_hz));
    const double angle_rad = Eigen::AngleAxisd(previous.linear().transpose() * next.linear()).angle();
    out[static_cast<std::size_t>(f)] =
        (next.translation() - previous.translation()).norm() + angle_rad * rotation_length_mm_per_rad;
    previous = next;
  }
  return out;
}

std::vector<double> linear_detrended(const std::vector<double>& v) {
  const std::size_t n = v.size();
  if (n < 2) return v;
  // Centred index, so that the slope and the mean are independent.
  const double centre = 0.5 * static_cast<double>(n - 1);
  double sxx = 0, sxy = 0;
  const double mean = mean_of(v);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i) - centre;
    sxx += x * x;
    sxy += x * (v[i] - mean);
  }
  const double slope = sxy / sxx;
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = v[i] - mean - slope * (static_cast<double>(i) - centre);
  return out;
}

double pearson_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.size() < 2) return std::nan("");
  const double ma = mean_of(a), mb = mean_of(b);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  // A constant series (up to rounding) has no correlation with anything.
  const double tiny = 1e-24 * static_cast<double>(a.size());
  if (!(saa > tiny * (1 + ma * ma)) || !(sbb > tiny * (1 + mb * mb))) return std::nan("");
  return sab / std::sqrt(saa * sbb);
}

SyncResult find_time_offset(const std::vector<double>& flow_px, const PoseLog& log, const HandEye& hand_eye,
                            double frame_rate_hz, const SyncOptions& options) {
  const int pairs = static_cast<int>(flow_px.size());
  if (pairs < kMinFramePairs)
    fail("sync: " + std::to_string(pairs + 1) + " video frames are too few to correlate (need at least " +
         std::to_string(kMinFramePairs + 1) + ")");
  if (!(frame_rate_hz > 0)) fail("sync: the frame rate must be > 0 Hz");
  if (!(options.grid_step_frames > 0 && options.grid_step_frames <= 1))
    fail("sync: the grid step must be in (0, 1] frame periods, not " + number_text(options.grid_step_frames));
  if (!(options.rotation_length_mm_per_rad >= 0)) fail("sync: the rotation length must be >= 0 mm/rad");
  const double mean_flow = mean_of(flow_px);
  if (!(mean_flow > 1e-3))
    fail("sync: the video shows no motion (mean optical flow " + number_text(mean_flow, 3) + " px/frame over " +
         std::to_string(pairs) + " frame pairs): there is nothing to correlate with the pose log");
  const std::vector<double> flow = options.detrend ? linear_detrended(flow_px) : flow_px;
  if (!(std_of(flow) > 1e-4 * mean_flow))
    fail("sync: the video's optical flow does not vary (" + number_text(mean_flow, 3) + " px/frame throughout" +
         (options.detrend ? ", or only linearly" : "") + "): an offset cannot be told from its neighbours");

  const auto [lo, hi] = search_range(log, pairs, frame_rate_hz, options);
  const auto score = [&](double offset_s) {
    std::vector<double> displacement =
        pose_displacement_signal(log, hand_eye, offset_s, frame_rate_hz, pairs, options.rotation_length_mm_per_rad);
    return pearson_correlation(flow, options.detrend ? linear_detrended(displacement) : displacement);
  };
  SyncResult result;
  result.searched_min_s = lo;
  result.searched_max_s = hi;
  result.frames_used = pairs + 1;
  result.flow_px = flow_px;
  const double step = options.grid_step_frames / frame_rate_hz;
  const long steps = static_cast<long>(std::floor((hi - lo) / step + 1e-9));
  int best = -1;
  for (long i = 0; i <= steps + 1; ++i) {
    if (i == steps + 1 && hi - (lo + steps * step) < 1e-3 * step) break;  // hi itself, unless the grid ended on it
    const double t = i <= steps ? lo + i * step : hi;
    const double r = score(t);
    result.curve_offset_s.push_back(t);
    result.curve_correlation.push_back(r);
    if (!std::isnan(r) && (best < 0 || r > result.curve_correlation[static_cast<std::size_t>(best)]))
      best = static_cast<int>(result.curve_offset_s.size() - 1);
  }
  if (best < 0)
    fail(log.path() + ": the camera's displacement per frame is constant" +
         std::string(options.detrend ? " (or changes only linearly)" : "") + " at every offset in " +
         range_text(lo, hi) + ": there is nothing to correlate with the video's optical flow");

  // Golden-section search for the peak within one grid step either side of the best grid point.
  double a = std::max(lo, result.curve_offset_s[static_cast<std::size_t>(best)] - step);
  double b = std::min(hi, result.curve_offset_s[static_cast<std::size_t>(best)] + step);
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  const auto value = [&](double t) {
    const double r = score(t);
    return std::isnan(r) ? -2.0 : r;
  };
  double c = b - ratio * (b - a), d = a + ratio * (b - a), fc = value(c), fd = value(d);
  while (b - a > 1e-7) {
    if (fc >= fd) {
      b = d, d = c, fd = fc;
      c = b - ratio * (b - a), fc = value(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + ratio * (b - a), fd = value(d);
    }
  }
  const double refined = 0.5 * (a + b), r_refined = value(refined);
  const double grid_best = result.curve_offset_s[static_cast<std::size_t>(best)];
  const double r_grid = result.curve_correlation[static_cast<std::size_t>(best)];
  result.time_offset_s = r_refined >= r_grid ? refined : grid_best;
  result.peak_correlation = std::max(r_refined, r_grid);
  result.peak_at_range_edge = result.time_offset_s - lo < step || hi - result.time_offset_s < step;
  result.displacement_mm = pose_displacement_signal(log, hand_eye, result.time_offset_s, frame_rate_hz, pairs,
                                                    options.rotation_length_mm_per_rad);
  return result;
}

SyncResult synchronize_sequence(const SequenceSettings& seq, const SyncOptions& options) {
  const int num_frames = sequence_frame_count(seq);
  if (num_frames - 1 < kMinFramePairs)
    fail("sync: " + std::to_string(num_frames) + " video frames are too few to correlate (need at least " +
         std::to_string(kMinFramePairs + 1) + ")");
  // The log first: a broken or too short log is refused before the video is read.
  const PoseLog log = seq.read_pose_log();
  search_range(log, num_frames - 1, seq.frame_rate_hz, options);
  int w = 0, h = 0;
  const std::vector<double> flow = video_flow_signal(seq, num_frames, options, &w, &h);
  SyncResult result = find_time_offset(flow, log, seq.hand_eye, seq.frame_rate_hz, options);
  result.flow_width_px = w;
  result.flow_height_px = h;
  return result;
}

}  // namespace c3reg
