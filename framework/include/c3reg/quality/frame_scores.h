// An alignment score for every frame of the video, not only the keyframes: a loss (quality.frame_loss) between the
// frame's target (depth from the depth estimator, or the grey frame) and the mesh rendered at the frame's camera
// pose under the registered transform, and where that frame's loss alone would put its camera. A frame whose own
// loss would move its camera beyond a tolerance is one whose ground truth should not be trusted: the pose log is
// off there, or the target disagrees with the model.
//
// Why not the loss's level: it follows how much a frame shows (a view down a smooth lumen has few edges and a high
// loss however well it is aligned), so an outlier rule on it flagged well-aligned frames in 5 of 24 runs with
// gradient correlation (docs/results.md). A move of the frame's own camera asks the frame itself.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "c3reg/camera_model.h"
#include "c3reg/edges.h"
#include "c3reg/edge_objective.h"
#include "c3reg/loss.h"
#include "c3reg/renderer.h"

namespace c3reg {

// The probes of one frame: its loss at the result (0), then with its camera turned by ±2·tolerance_deg about its
// own x, y, z axes (1, 2; 3, 4; 5, 6) and shifted by ±2·tolerance_mm along them (7 ... 12).
constexpr int kFrameProbeCount = 13;
// A probe below the result counts only when it is lower by this fraction of the frame's steepest rise over the
// probes: on an axis the frame hardly constrains (the roll of a view down a lumen) the loss changes only by its
// pixel staircase, and that must not read as a preferred move. With gradient correlation no probe of 3,900 frames
// of 39 well-registered synthetic runs fell below its result at all, while pose-log errors of 1 mm or 1 deg gave
// drops of 0.34 or more (docs/results.md, "One edge error per loss, and frames that ask their own loss").
constexpr double kFrameDropFraction = 0.1;

struct FrameOwnMinimum {
  // Per axis of the frame's camera (alpha, beta, gamma, tx, ty, tz): the minimum of the parabola through the
  // result and its two probes, in tolerances, clamped to ±2 (the probe step; beyond it the probes cannot tell);
  // ±2 also for a non-convex axis that falls, 0 for one that is flat. Descriptive: a |shift| past 1 on an axis the
  // frame hardly constrains is not evidence; `beyond` and `drop` decide.
  std::array<double, 6> shift{};
  std::array<bool, 6> beyond{};  // the frame's own minimum lies beyond the tolerance along this axis
  // How far the lowest probe falls below the result, as a fraction of the steepest rise over the probes (0 when
  // no probe is lower, or none rises): the frame's evidence that its camera belongs elsewhere. Some axis is
  // beyond exactly when drop > kFrameDropFraction.
  double drop = 0;
};
// costs: the kFrameProbeCount losses of one frame, in the order above.
FrameOwnMinimum frame_own_minimum(const double* costs, double drop_fraction);

struct FrameScoreSettings {
  double scale = 0.25;         // image scale of the scoring
  double tolerance_deg = 0.5;  // a frame is suspect when its own loss would turn its camera by more than this
  double tolerance_mm = 0.5;   // ... or shift it by more than this
};

struct FrameScores {
  std::vector<int> frames;
  std::vector<double> loss;
  std::vector<bool> is_keyframe;
  std::vector<FrameOwnMinimum> own_minimum;
  std::vector<bool> suspect;  // the frame's own minimum lies beyond the tolerance along some axis
  double median = 0, mad = 0, keyframe_max = 0;  // of the loss, to describe it; suspect does not read them
  double scale = 0, tolerance_deg = 0, tolerance_mm = 0;
  std::string loss_name;  // the loss the frames were scored with (quality.frame_loss, resolved)
  bool in_verdict = true;  // see QualitySettings::frame_loss_in_verdict
  int suspect_count() const;
};

constexpr const char* kFrameScoresHeader =
    "frame,loss,is_keyframe,suspect,shift_alpha,shift_beta,shift_gamma,shift_tx,shift_ty,shift_tz,own_drop";

// target_image(f): the frame's target image at full camera size (as the registration makes it).
FrameScores score_frames(const Renderer& renderer, const Loss& loss, const std::shared_ptr<const CameraModel>& camera,
                         const cv::Mat& scope_mask, const EdgeSettings& edges, FeatureDomain domain,
                         const FrameScoreSettings& settings, const std::vector<int>& frames,
                         const std::vector<int>& keyframes, const std::vector<Eigen::Isometry3d>& T_world_camera,
                         const std::function<cv::Mat(int)>& target_image, const Eigen::Isometry3d& T_world_model,
                         int threads, const ObjectiveLabels& labels = {});

std::string frame_scores_csv(const FrameScores& scores);
cv::Mat frame_scores_chart(const FrameScores& scores, const std::string& loss_name);

}  // namespace c3reg
