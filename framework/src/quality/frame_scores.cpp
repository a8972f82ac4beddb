// Per-frame alignment scores at the registered transform (see the header).
#include "c3reg/quality/frame_scores.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "c3reg/chart.h"
#include "c3reg/error.h"
#include "c3reg/sequence_inputs.h"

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

FrameScores score_frames(const Renderer& renderer, const Loss& loss, const std::shared_ptr<const CameraModel>& camera,
                         const cv::Mat& scope_mask, const EdgeSettings& edges, FeatureDomain domain, double scale,
                         const std::vector<int>& frames, const std::vector<int>& keyframes,
                         const std::vector<Eigen::Isometry3d>& T_world_camera,
                         const std::function<cv::Mat(int)>& target_image, const Eigen::Isometry3d& T_world_model,
                         int threads, const ObjectiveLabels& labels) {
  if (frames.size() != T_world_camera.size()) fail("internal error: score_frames: frames and poses differ in number");
  FrameScores out;
  out.scale = scale;
  auto stage_camera = camera_at_scale(camera, scale);
  const cv::Mat mask = mask_at_camera_size(scope_mask, *stage_camera);
  // A chunk of frames at a time: an objective holds its targets' features, and a whole video's would not fit.
  constexpr std::size_t kChunk = 16;
  for (std::size_t first = 0; first < frames.size(); first += kChunk) {
    const std::size_t last = std::min(frames.size(), first + kChunk);
    std::vector<Eigen::Isometry3d> poses(T_world_camera.begin() + first, T_world_camera.begin() + last);
    std::vector<cv::Mat> targets;
    for (std::size_t i = first; i < last; ++i) targets.push_back(image_at_camera_size(target_image(frames[i]), *stage_camera));
    ObjectiveLabels chunk_labels = labels;  // the chunk's own frames, for what an error names
    chunk_labels.frames.assign(frames.begin() + first, frames.begin() + last);
    EdgeObjective objective(renderer, loss, *stage_camera, mask, edges, poses, targets, T_world_model,
                            TransformParams::Ones(), threads, domain, RotationPivot::KeyframeCameras, chunk_labels);
    const std::vector<double> costs = objective.keyframe_costs(T_world_model);
    for (std::size_t i = first; i < last; ++i) {
      out.frames.push_back(frames[i]);
      out.loss.push_back(costs[i - first]);
      out.is_keyframe.push_back(std::find(keyframes.begin(), keyframes.end(), frames[i]) != keyframes.end());
    }
  }
  out.median = median_of(out.loss);
  std::vector<double> deviations;
  for (double l : out.loss) deviations.push_back(std::abs(l - out.median));
  out.mad = median_of(deviations);
  out.keyframe_max = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < out.loss.size(); ++i)
    if (out.is_keyframe[i]) out.keyframe_max = std::max(out.keyframe_max, out.loss[i]);
  // A frame is suspect when it is an outlier among the frames (5 robust standard deviations) and worse than every
  // keyframe, whose alignment the search itself made as good as it could.
  const double threshold = out.median + 5 * 1.4826 * out.mad;
  // Every loss is finite: the objective refuses a non-finite cost with an error naming the loss and the frame.
  for (double l : out.loss) out.suspect.push_back(l > threshold && l > out.keyframe_max);
  return out;
}

std::string frame_scores_csv(const FrameScores& s) {
  std::ostringstream csv;
  csv << "frame,loss,is_keyframe,suspect\n";
  csv.precision(10);
  for (std::size_t i = 0; i < s.frames.size(); ++i)
    csv << s.frames[i] << "," << s.loss[i] << "," << (s.is_keyframe[i] ? 1 : 0) << "," << (s.suspect[i] ? 1 : 0) << "\n";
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
