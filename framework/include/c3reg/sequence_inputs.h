// Inputs every job reads from a sequence the same way: the scope's mask, the number of video frames, the keyframes.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include <opencv2/core.hpp>

#include "c3reg/camera_model.h"
#include "c3reg/depth_estimator.h"
#include "c3reg/feature_domain.h"
#include "c3reg/run_config.h"

namespace c3reg {

// The sequence's mask as CV_8U 0/255 (non-zero = usable image), or an empty Mat when the sequence has none.
// Error naming the file when it is missing, unreadable or not width x height.
cv::Mat load_sequence_mask(const SequenceSettings& sequence, int width_px, int height_px);

// The camera of a coarse-to-fine stage (or a preview) at `scale` of the full one: the full camera itself at 1.
std::shared_ptr<const CameraModel> camera_at_scale(std::shared_ptr<const CameraModel> camera, double scale);

// A coarse-to-fine stage's (or a preview's) inputs at its camera's size, as the registration makes them. The mask
// (CV_8U 0/255; empty stays empty): area-averaged, then image where over half. An image (depth, grey): area-averaged,
// so the per-pixel noise of the full frame drops as a real lower-resolution sensor's would, with sample centres
// matching ScaledCamera's; returned as it is when already that size.
cv::Mat mask_at_camera_size(const cv::Mat& mask, const CameraModel& camera);
cv::Mat image_at_camera_size(const cv::Mat& image, const CameraModel& camera);

// The estimator's target depth for a keyframe, checked: CV_32F of the keyframe's width_px x height_px, else Error
// naming the estimator (`name`, as configured) and the frame.
cv::Mat estimate_target_depth(const DepthEstimator& estimator, const std::string& name, const KeyframeInput& keyframe);

// registration.domain edges: the frame's predicted edge image (sequence.edges_path), which must be of the camera's
// size (width x height), 8- or 16-bit, grey or colour (then its grey). Returns CV_32F, 1 where the image reaches
// sequence.edges_threshold of its type's full scale, else 0. Error naming the file otherwise.
cv::Mat read_edge_map(const SequenceSettings& sequence, int frame, int width_px, int height_px);

// sequence.num_frames when set, else the number of consecutive RGB frames from frame 0 (Error naming the first
// frame's path when there is none), or a video's header count.
int sequence_frame_count(const SequenceSettings& sequence);

// The run's keyframes. select: interval gives keyframes.indices(); select: edges scores candidate frames on their
// target edges at the finest stage's scale, as that stage's loss sees them, and takes the D-optimal set
// (keyframe_selection.h). target_at(frame) is a frame's target image of the domain at full camera size
// (frame_target_image). mask_full is the scope mask at full size (empty = none).
std::vector<int> choose_keyframes(const RunConfig& run, std::shared_ptr<const CameraModel> camera,
                                  const cv::Mat& mask_full, FeatureDomain domain, int num_frames,
                                  const std::function<cv::Mat(int)>& target_at);

// Where the frames are: the video file, or the folder of frame files.
std::string sequence_frames_path(const SequenceSettings& sequence);

// Every file and folder a job reads from the sequence (the config, mesh, frames, pose log, mask, and a depth
// estimator's `folder`), for refusing an output that would replace one of them (refuse_output_over_inputs).
std::vector<std::string> sequence_input_paths(const RunConfig& run);

}  // namespace c3reg
