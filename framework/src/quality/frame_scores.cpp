// Per-frame alignment scores at the registered transform (see the header).
#include "c3reg/quality/frame_scores.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "c3reg/chart.h"
#include "c3reg/error.h"
#include "c3reg/sequence_inputs.h"
#include "c3reg/transform.h"

namespace c3reg {

namespace {

double median_of(std::vector<double> v) {
  if (v.empty()) return 0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + mid, v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + mid));
  return m;
}

}  // namespace

int FrameScores::suspect_count() const { return static_cast<int>(std::count(suspect.begin(), suspect.end(), true)); }

FrameOwnMinimum frame_own_minimum(const double* costs, double drop_fraction) {
  FrameOwnMinimum m;
  const double L0 = costs[0];
  double rise = 0, lowest = L0;
  for (int c = 1; c < kFrameProbeCount; ++c) {
    rise = std::max(rise, costs[c] - L0);
    lowest = std::min(lowest, costs[c]);
  }
  // A frame whose loss rises nowhere (it sees nothing the probes change) holds no evidence either way.
  if (!(rise > 0)) return m;
  m.drop = (L0 - lowest) / rise;
  for (int i = 0; i < 6; ++i) {
    const double Lp = costs[1 + 2 * i], Lm = costs[2 + 2 * i];
    // A probe lower than the result means the frame's own minimum lies past half a step, the tolerance (for a
    // parabola, and a non-convex axis is past it anyway). The drop must also stand out against the frame's
    // steepest rise: on an axis the frame hardly constrains, the loss's pixel staircase alone dips below it.
    m.beyond[i] = L0 - std::min(Lp, Lm) > drop_fraction * rise;
    const double curvature = Lp + Lm - 2 * L0;  // of the parabola through the three, in units of the probe step
    double vertex = 0;                           // in probe steps
    if (curvature > 0) vertex = std::clamp((Lm - Lp) / (2 * curvature), -1.0, 1.0);
    else if (m.beyond[i]) vertex = Lp <= Lm ? 1.0 : -1.0;  // not convex, and falling: the lower side, a step or more
    // (not convex and not falling by more than the staircase: flat, no shift to report)
    // The probe step is twice the tolerance, so the shift in tolerances is twice the vertex in steps.
    m.shift[i] = 2 * vertex;
  }
  return m;
}

FrameScores score_frames(const Renderer& renderer, const Loss& loss, const std::shared_ptr<const CameraModel>& camera,
                         const cv::Mat& scope_mask, const EdgeSettings& edges, FeatureDomain domain,
                         const FrameScoreSettings& settings, const std::vector<int>& frames,
                         const std::vector<int>& keyframes, const std::vector<Eigen::Isometry3d>& T_world_camera,
                         const std::function<cv::Mat(int)>& target_image, const Eigen::Isometry3d& T_world_model,
                         int threads, const ObjectiveLabels& labels) {
  if (frames.size() != T_world_camera.size()) fail("internal error: score_frames: frames and poses differ in number");
  if (!(settings.tolerance_deg > 0) || !(settings.tolerance_mm > 0))
    fail("internal error: score_frames: the tolerances must be positive");
  FrameScores out;
  out.scale = settings.scale;
  out.tolerance_deg = settings.tolerance_deg;
  out.tolerance_mm = settings.tolerance_mm;
  auto stage_camera = camera_at_scale(camera, settings.scale);
  const cv::Mat mask = mask_at_camera_size(scope_mask, *stage_camera);
  // The probes: the frame's camera at the result, then moved by ± twice the tolerance along each of its own six
  // axes (turned about its centre, shifted along its axes), as a pose-log error at that frame would move it.
  std::vector<Eigen::Isometry3d> probe(kFrameProbeCount, Eigen::Isometry3d::Identity());
  for (int i = 0; i < 6; ++i) {
    const double step = 2 * (i < 3 ? settings.tolerance_deg * M_PI / 180 : settings.tolerance_mm);
    for (int sign = 0; sign < 2; ++sign) {
      TransformParams d = TransformParams::Zero();
      d[i] = sign == 0 ? step : -step;
      probe[1 + 2 * i + sign] = transform_from_params(d);
    }
  }
  const Eigen::Isometry3d T_model_world = T_world_model.inverse();
  // A chunk of frames at a time: an objective holds its targets' features, and a whole video's would not fit.
  constexpr std::size_t kChunk = 16;
  for (std::size_t first = 0; first < frames.size(); first += kChunk) {
    const std::size_t last = std::min(frames.size(), first + kChunk), K = last - first;
    std::vector<Eigen::Isometry3d> poses(T_world_camera.begin() + first, T_world_camera.begin() + last);
    std::vector<cv::Mat> targets;
    for (std::size_t i = first; i < last; ++i) targets.push_back(image_at_camera_size(target_image(frames[i]), *stage_camera));
    ObjectiveLabels chunk_labels = labels;  // the chunk's own frames, for what an error names
    chunk_labels.frames.assign(frames.begin() + first, frames.begin() + last);
    EdgeObjective objective(renderer, loss, *stage_camera, mask, edges, poses, targets, T_world_model,
                            TransformParams::Ones(), threads, domain, RotationPivot::KeyframeCameras, chunk_labels);
    std::vector<std::vector<Eigen::Isometry3d>> candidates(kFrameProbeCount, std::vector<Eigen::Isometry3d>(K));
    for (int c = 0; c < kFrameProbeCount; ++c)
      for (std::size_t k = 0; k < K; ++k) candidates[c][k] = T_model_world * poses[k] * probe[c];
    const std::vector<double> costs = objective.keyframe_costs_at_camera_poses(candidates);
    for (std::size_t k = 0; k < K; ++k) {
      double frame_costs[kFrameProbeCount];
      for (int c = 0; c < kFrameProbeCount; ++c) frame_costs[c] = costs[c * K + k];
      const std::size_t i = first + k;
      out.frames.push_back(frames[i]);
      out.loss.push_back(frame_costs[0]);
      out.is_keyframe.push_back(std::find(keyframes.begin(), keyframes.end(), frames[i]) != keyframes.end());
      out.own_minimum.push_back(frame_own_minimum(frame_costs, kFrameDropFraction));
    }
  }
  out.median = median_of(out.loss);
  std::vector<double> deviations;
  for (double l : out.loss) deviations.push_back(std::abs(l - out.median));
  out.mad = median_of(deviations);
  out.keyframe_max = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < out.loss.size(); ++i)
    if (out.is_keyframe[i]) out.keyframe_max = std::max(out.keyframe_max, out.loss[i]);
  // A frame is suspect when its own loss would move its camera beyond the tolerance along some axis: its target
  // and the registered model disagree there by more than a registration may, whatever the loss's level (which
  // follows how much the frame shows, not how well it is aligned).
  for (const auto& m : out.own_minimum)
    out.suspect.push_back(std::any_of(m.beyond.begin(), m.beyond.end(), [](bool b) { return b; }));
  return out;
}

std::string frame_scores_csv(const FrameScores& s) {
  std::ostringstream csv;
  csv << kFrameScoresHeader << "\n";
  csv.precision(10);
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    csv << s.frames[i] << "," << s.loss[i] << "," << (s.is_keyframe[i] ? 1 : 0) << "," << (s.suspect[i] ? 1 : 0);
    for (int a = 0; a < 6; ++a) csv << "," << s.own_minimum[i].shift[a];
    csv << "," << s.own_minimum[i].drop;
    csv << "\n";
  }
  return csv.str();
}

cv::Mat frame_scores_chart(const FrameScores& s, const std::string& loss_name) {
  chart::LineChart c;
  c.title = "Alignment of every frame at the registered transform (" + loss_name + ", lower is better)";
  c.x_label = "frame";
  c.y_label = "loss";
  chart::Series all{"every frame", {}, {}, {}}, keys{"keyframes", {}, {}, {}}, bad{"suspect", {}, {}, {}};
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    c.x.push_back(s.frames[i]);
    all.y.push_back(s.loss[i]);
    keys.y.push_back(s.is_keyframe[i] ? s.loss[i] : std::nan(""));
    bad.y.push_back(s.suspect[i] ? s.loss[i] : std::nan(""));
  }
  c.series = {all, keys};
  if (s.suspect_count() > 0) c.series.push_back(bad);
  return chart::draw(c, 1200, 500);
}

}  // namespace c3reg
