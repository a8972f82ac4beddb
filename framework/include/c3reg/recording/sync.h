// Video / pose-log temporal synchronization, as the paper did it: the relative offset between the two clocks is the
// one that maximizes the correlation between the video's optical flow magnitude and the camera's pose displacement.
// The result is sequence.pose_start_time_s (C3VD: poseStartTime), the pose-log time of video frame 0, so that
// frame f is at pose-log time time_offset_s + f / frame_rate_hz.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "c3reg/hand_eye.h"
#include "c3reg/pose_log.h"
#include "c3reg/run_config.h"

namespace c3reg {

struct SyncOptions {
  // Optical flow is computed on grey frames resized to this width (px): flow needs texture, not detail, and a
  // small image keeps a long video quick. Flow magnitudes are in px of this width.
  int flow_width_px = 240;
  // The scope mask is eroded by this many working-width px, so the sharp mask border (which does not move) and
  // the dark vignette next to it do not enter the flow statistic.
  int mask_erosion_px = 4;
  // Rotation counts as displacement times this length (mm/rad): a rotation by θ moves the image as much as a
  // translation by θ · distance across the view, and the colon wall is typically 20-30 mm away.
  double rotation_length_mm_per_rad = 25;
  // Coarse grid step of the offset search, in frame periods; the best grid point is refined to sub-frame
  // precision by golden-section search within one step on either side.
  double grid_step_frames = 0.1;
  // Remove each signal's least-squares line over the frames before correlating. How many px of flow a mm of
  // motion makes depends on how near the wall is, which drifts as the camera travels; without this, a drift
  // over a clip of a few seconds moved the peak by up to ~3 frames on synthetic sequences (to 0.1 with it).
  bool detrend = true;
  // Search window (s, pose-log time of frame 0); NaN = the whole range where the log covers the video.
  double min_offset_s = std::numeric_limits<double>::quiet_NaN();
  double max_offset_s = std::numeric_limits<double>::quiet_NaN();
};

// The per-frame-pair signals; element f is the motion from frame f to frame f + 1.
struct SyncResult {
  double time_offset_s = 0;     // pose-log time of frame 0 (sequence.pose_start_time_s)
  double peak_correlation = 0;  // Pearson r of the two signals at time_offset_s (detrended if options.detrend)
  std::vector<double> curve_offset_s, curve_correlation;  // the coarse grid: r per candidate offset (NaN = undefined)
  std::vector<double> flow_px;          // mean optical flow magnitude (px/frame at flow_width_px)
  std::vector<double> displacement_mm;  // camera displacement at time_offset_s (mm/frame, rotation weighted)
  int frames_used = 0;
  int flow_width_px = 0, flow_height_px = 0;  // working size of the flow images
  double searched_min_s = 0, searched_max_s = 0;  // the frame-0 times searched
  // The peak lies within one grid step of the searched range's end: the true offset may be outside it.
  bool peak_at_range_edge = false;
};

// Mean optical-flow magnitude (px) from grey0 to grey1 (CV_8U, same size) over the non-zero pixels of mask
// (CV_8U, same size; empty = every pixel). Dense Farnebäck flow.
double mean_flow_magnitude(const cv::Mat& grey0, const cv::Mat& grey1, const cv::Mat& mask);

// The video signal of frames 0 .. num_frames-1 of the sequence: mean_flow_magnitude of each consecutive pair, on
// frames resized to options.flow_width_px inside the eroded scope mask. *width_px / *height_px get the working
// size when not null. Error naming the frame when one is missing or of another size.
std::vector<double> video_flow_signal(const SequenceSettings& sequence, int num_frames, const SyncOptions& options,
                                      int* width_px = nullptr, int* height_px = nullptr);

// The pose signal for offset_s: element f is the displacement between camera poses B(offset_s + f / fps) and
// B(offset_s + (f + 1) / fps), B from equation 2: translation norm (mm) + rotation angle (rad) ·
// rotation_length_mm_per_rad. The log must cover [offset_s, offset_s + num_pairs / fps].
std::vector<double> pose_displacement_signal(const PoseLog& log, const HandEye& hand_eye, double offset_s,
                                             double frame_rate_hz, int num_pairs, double rotation_length_mm_per_rad);

// v minus its least-squares line over the index (a series shorter than 2 is returned as it is).
std::vector<double> linear_detrended(const std::vector<double>& v);

// Pearson correlation of two equally long series; NaN when either is constant or they are shorter than 2.
double pearson_correlation(const std::vector<double>& a, const std::vector<double>& b);

// The offset search for a given video signal (one value per frame pair). Error naming the pose log when it does
// not cover the video at any offset in the window, and when no offset gives a defined correlation (the camera's
// displacement does not vary); Error when the video signal is too short or shows no motion.
SyncResult find_time_offset(const std::vector<double>& flow_px, const PoseLog& log, const HandEye& hand_eye,
                            double frame_rate_hz, const SyncOptions& options);

// The whole job on a sequence: frame count, flow signal, pose log (sequence.pose_log_path), search.
SyncResult synchronize_sequence(const SequenceSettings& sequence, const SyncOptions& options);

}  // namespace c3reg
