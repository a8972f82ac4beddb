// The run's keyframes from its config: the paper's interval, or the frames whose target edges inform the
// registration most (the algorithm is keyframe_selection.cpp; this reads the frames as the finest stage sees them).
#include "c3reg/edges.h"
#include "c3reg/error.h"
#include "c3reg/feature_domain.h"
#include "c3reg/keyframe_selection.h"
#include "c3reg/sequence_inputs.h"

namespace c3reg {

std::vector<int> choose_keyframes(const RunConfig& run, std::shared_ptr<const CameraModel> camera,
                                  const cv::Mat& mask_full, FeatureDomain domain, int num_frames,
                                  const std::function<cv::Mat(int)>& target_at) {
  const KeyframeSettings& kf = run.keyframes;
  if (kf.select == "interval") return kf.indices(num_frames);
  if (kf.select != "edges") fail("keyframes.select '" + kf.select + "': expected interval or edges");
  // The finest stage decides the final accuracy, and the coarse ones see the same edges blurred.
  const auto finest = camera_at_scale(std::move(camera), run.registration.scales.back());
  const CameraModel& at = *finest;
  const cv::Mat scope = mask_full.empty() ? cv::Mat(at.height_px(), at.width_px(), CV_8U, cv::Scalar(255))
                                          : mask_at_camera_size(mask_full, at);
  const cv::Mat valid = make_valid_mask(scope, run.edges.border_erosion_px);
  const KeyframeSelection chosen = select_keyframes_by_information(
      num_frames, kf.K, kf.candidates_per_window, [&](int frame) {
        const cv::Mat image = image_at_camera_size(target_at(frame), at);
        KeyframeFeatures features;
        compute_target_features(domain, image, valid, run.edges, kNeedBlurredEdges, &features);
        return edge_information(features.blurred_edges, valid);
      });
  return chosen.frames;
}

}  // namespace c3reg
