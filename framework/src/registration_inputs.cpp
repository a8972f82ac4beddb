// Loading a registration's inputs and building its per-stage objectives (moved out of the registration job so the
// landscape builds the very same objective).
#include "c3reg/registration_inputs.h"

#include <chrono>
#include <utility>
#include <opencv2/imgproc.hpp>

#include "c3reg/depth_estimator.h"
#include "c3reg/pose_log.h"
#include "c3reg/sequence_inputs.h"

namespace c3reg {

RegistrationInputs load_registration_inputs(const RunConfig& run, const Registry& registry) {
  const SequenceSettings& seq = run.sequence;
  RegistrationInputs in;
  in.camera = registry.create<CameraModel>(run.camera.name, run.camera.params);
  in.renderer = registry.create<Renderer>(run.renderer.name, run.renderer.params);
  in.depth_estimator = registry.create<DepthEstimator>(run.depth_estimator.name, run.depth_estimator.params);
  in.loss = registry.create<Loss>(run.loss.name, run.loss.params);
  in.edge_error = choose_edge_error_px(run.quality.edge_error_px, *in.loss, run.loss.name);
  // The frame scores' own loss (resolve_run_config named it), with its declared defaults.
  if (run.quality.frame_scores && run.quality.frame_loss != run.loss.name)
    in.frame_loss = registry.create<Loss>(run.quality.frame_loss,
                                          default_params(registry.require(ComponentKind::Loss, run.quality.frame_loss)));
  const int W = in.camera->width_px(), H = in.camera->height_px();

  // Every input is read and checked before the first render.
  in.frames = open_frame_source(seq, W, H);
  in.num_frames = in.frames->frame_count();
  in.pose_log = std::make_unique<PoseLog>(seq.read_pose_log());
  in.mask = load_sequence_mask(seq, W, H);
  in.domain = feature_domain_from_name(run.registration.domain);
  in.keyframes = choose_keyframes(run, in.camera, in.mask, in.domain, in.num_frames,
                                  [&](int frame) { return frame_target_image(run, in, frame); });
  for (int f : in.keyframes)
    in.T_world_camera.push_back(camera_pose_from_robot(seq.hand_eye, in.pose_log->at(seq.frame_time_s(f))));
  in.rgb.resize(in.keyframes.size());
  in.target_images.resize(in.keyframes.size());
  for (std::size_t k = 0; k < in.keyframes.size(); ++k)
    in.target_images[k] = frame_target_image(run, in, in.keyframes[k], &in.rgb[k]);
  const auto t_mesh = std::chrono::steady_clock::now();
  in.mesh = std::make_unique<Mesh>(load_obj(seq.mesh_path));
  in.renderer->set_mesh(*in.mesh);
  in.mesh_load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_mesh).count();
  return in;
}

cv::Mat frame_target_image(const RunConfig& run, const RegistrationInputs& inputs, int frame, cv::Mat* rgb) {
  return frame_target_image(run, *inputs.camera, *inputs.depth_estimator, inputs.domain, *inputs.frames, inputs.mask,
                            frame, rgb);
}

KeyframeInput keyframe_input(const SequenceSettings& sequence, const CameraModel& camera, FrameSource& frames,
                             const cv::Mat& mask, int frame, const cv::Mat& rgb) {
  KeyframeInput kf;
  kf.frame_index = frame;
  kf.rgb_path = frames.frame_name(frame);
  kf.width_px = camera.width_px();
  kf.height_px = camera.height_px();
  kf.rgb = rgb.empty() ? frames.read(frame) : rgb;
  kf.sequence_dir = sequence.dir;
  kf.mask = mask;
  return kf;
}

cv::Mat frame_target_image(const RunConfig& run, const CameraModel& camera, const DepthEstimator& estimator,
                           FeatureDomain domain, FrameSource& frames, const cv::Mat& mask, int frame, cv::Mat* rgb) {
  // The edges domain's target is a file of its own: the frame is decoded only for a caller that wants it (the
  // quality report scores every frame of the video and does not).
  if (domain == FeatureDomain::Edges && !rgb)
    return read_edge_map(run.sequence, frame, camera.width_px(), camera.height_px());
  const KeyframeInput kf = keyframe_input(run.sequence, camera, frames, mask, frame);
  if (rgb) *rgb = kf.rgb;
  return target_image(run, estimator, domain, kf);
}

cv::Mat target_image(const RunConfig& run, const DepthEstimator& estimator, FeatureDomain domain,
                     const KeyframeInput& kf) {
  if (domain == FeatureDomain::Colour) {
    // Video is gamma-encoded; the edges are taken of linear intensity, as the render's (sRGB's 2.2).
    cv::Mat grey, linear;
    cv::cvtColor(kf.rgb, grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(grey, CV_32F, 1.0 / 255.0);
    cv::pow(grey, 2.2, linear);
    return linear;
  }
  // Binarized at full size: reduced to a stage's size with INTER_AREA, a contour one pixel wide stays above 0.
  if (domain == FeatureDomain::Edges) return read_edge_map(run.sequence, kf.frame_index, kf.width_px, kf.height_px);
  return estimate_target_depth(estimator, run.depth_estimator.name, kf);
}

std::shared_ptr<const CameraModel> stage_camera(const RunConfig& run, const RegistrationInputs& inputs, std::size_t stage) {
  return camera_at_scale(inputs.camera, run.registration.scales.at(stage));
}

TransformParams stage_half_range(const RegistrationSettings& settings, std::size_t stage) {
  TransformParams half_range;
  half_range << TransformParams::Constant(settings.rotation_bound_rad).head<3>(),
      TransformParams::Constant(settings.translation_bound_mm).head<3>();
  for (std::size_t s = 0; s < stage; ++s) half_range *= settings.stage_shrink;
  return half_range;
}

ObjectiveLabels objective_labels(const RunConfig& run, std::vector<int> frames) {
  return ObjectiveLabels{run.renderer.name, run.loss.name, std::move(frames)};
}

std::unique_ptr<EdgeObjective> make_stage_objective(const RunConfig& run, const RegistrationInputs& inputs,
                                                    std::size_t stage, const Eigen::Isometry3d& T_center,
                                                    const TransformParams& half_range) {
  // sigma_px is in the stage's own pixels: the blur, and with it the capture range, is widest in full-resolution
  // terms at the coarsest stage, where the misalignment is largest (a Gaussian pyramid's habit).
  return make_objective_at(run, inputs, *stage_camera(run, inputs, stage), inputs.T_world_camera, inputs.target_images,
                           inputs.keyframes, T_center, half_range);
}

std::unique_ptr<EdgeObjective> make_objective_at(const RunConfig& run, const RegistrationInputs& inputs,
                                                 const CameraModel& camera,
                                                 const std::vector<Eigen::Isometry3d>& T_world_camera,
                                                 const std::vector<cv::Mat>& target_images,
                                                 const std::vector<int>& frames, const Eigen::Isometry3d& T_center,
                                                 const TransformParams& half_range) {
  std::vector<cv::Mat> images_s;
  for (const auto& image : target_images) images_s.push_back(image_at_camera_size(image, camera));
  return std::make_unique<EdgeObjective>(*inputs.renderer, *inputs.loss, camera, mask_at_camera_size(inputs.mask, camera),
                                         run.edges, T_world_camera, images_s, T_center, half_range, run.threads,
                                         inputs.domain, rotation_pivot_from_name(run.registration.pivot),
                                         objective_labels(run, frames));
}

}  // namespace c3reg
