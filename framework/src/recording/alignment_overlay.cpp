// The manual-alignment overlay: one render at a frame's camera pose under a candidate T_initial, composed with the
// video frame. Set up as a registration stage at the preview scale (camera, mask, ray table, edge settings), so
// what the user lines up is what the registration will compare.
#include "c3reg/recording/alignment_overlay.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "c3reg/edges.h"
#include "c3reg/error.h"
#include "c3reg/image_io.h"
#include "c3reg/registration_inputs.h"
#include "c3reg/sequence_inputs.h"

namespace c3reg {

namespace {

// The full-size columns (or rows) each preview pixel stands for: ScaledCamera's pixel p sees full pixel
// (p + 0.5) / s - 0.5, so full pixel q is nearest to p = floor((q + 0.5) · s). Returns, per p, the first q of its
// run and (at p + 1) one past its last: nondecreasing, so each p owns one contiguous run.
std::vector<int> preview_pixel_runs(int full_size, int preview_size) {
  const double s = static_cast<double>(preview_size) / full_size;
  std::vector<int> first(preview_size + 1, full_size);
  for (int q = full_size - 1; q >= 0; --q)
    first[std::clamp(static_cast<int>(std::floor((q + 0.5) * s)), 0, preview_size - 1)] = q;
  for (int p = preview_size - 1; p >= 0; --p) first[p] = std::min(first[p], first[p + 1]);
  return first;
}

}  // namespace

OverlayMode overlay_mode_from_name(const std::string& name) {
  if (name == "edges") return OverlayMode::Edges;
  if (name == "shading") return OverlayMode::Shading;
  fail("unknown overlay mode '" + name + "': expected edges or shading");
}

const char* overlay_mode_name(OverlayMode mode) { return mode == OverlayMode::Edges ? "edges" : "shading"; }

AlignmentOverlay::AlignmentOverlay(const RunConfig& run, const Registry& registry, double preview_scale)
    : run_(run),
      domain_(feature_domain_from_name(run.registration.domain)),
      camera_(registry.create<CameraModel>(run.camera.name, run.camera.params)),
      renderer_(registry.create<Renderer>(run.renderer.name, run.renderer.params)),
      depth_estimator_(registry.create<DepthEstimator>(run.depth_estimator.name, run.depth_estimator.params)),
      pose_log_(run.sequence.read_pose_log()) {
  if (!(preview_scale > 0 && preview_scale <= 1))
    fail("preview scale " + number_text(preview_scale) + ": must be in (0, 1] (a fraction of the camera's size)");
  const int W = camera_->width_px(), H = camera_->height_px();
  frames_ = open_frame_source(run_.sequence, W, H);
  num_frames_ = frames_->frame_count();
  mask_full_ = load_sequence_mask(run_.sequence, W, H);
  // The keyframes the registration of this config will use, chosen the same way.
  auto target_at = [&](int frame) {
    return frame_target_image(run, *camera_, *depth_estimator_, domain_, *frames_, mask_full_, frame);
  };
  keyframes_ = choose_keyframes(run, camera_, mask_full_, domain_, num_frames_, target_at);
  if (!mask_full_.empty()) outside_mask_ = mask_full_ == 0;
  preview_camera_ = camera_at_scale(camera_, preview_scale);
  const int w = preview_camera_->width_px(), h = preview_camera_->height_px();
  const cv::Mat mask_preview =
      mask_full_.empty() ? cv::Mat(h, w, CV_8U, cv::Scalar(255)) : mask_at_camera_size(mask_full_, *preview_camera_);
  rays_ = make_ray_table(*preview_camera_, mask_full_.empty() ? cv::Mat() : mask_preview);
  valid_ = make_valid_mask(mask_preview, run_.edges.border_erosion_px);
  mesh_ = load_obj(run_.sequence.mesh_path);
  renderer_->set_mesh(mesh_);
}

AlignmentOverlay::~AlignmentOverlay() = default;

Eigen::Isometry3d AlignmentOverlay::camera_pose(int frame) const {
  return camera_pose_from_robot(run_.sequence.hand_eye, pose_log_.at(run_.sequence.frame_time_s(frame)));
}

const cv::Mat& AlignmentOverlay::frame_rgb(int frame) {
  if (frame < 0 || frame >= num_frames_)
    fail("frame " + std::to_string(frame) + " is outside the sequence's " + std::to_string(num_frames_) +
         " frames (0 to " + std::to_string(num_frames_ - 1) + ")");
  if (frame != rgb_frame_) {
    rgb_ = frames_->read(frame);
    rgb_frame_ = frame;
  }
  return rgb_;
}

const cv::Mat& AlignmentOverlay::target_edges(int frame) {
  if (frame == target_frame_) return target_edges_;
  // The target edges the registration of this config compares: of the estimated depth, the grey frame or the
  // predicted edge image, as its domain says.
  const cv::Mat target = target_image(
      run_, *depth_estimator_, domain_,
      keyframe_input(run_.sequence, *camera_, *frames_, mask_full_, frame, frame_rgb(frame)));
  KeyframeFeatures features;
  compute_target_features(domain_, image_at_camera_size(target, *preview_camera_), valid_, run_.edges, kNeedEdges,
                          &features);
  target_edges_ = features.edges.clone();
  target_frame_ = frame;
  return target_edges_;
}

AlignmentView AlignmentOverlay::compose(int frame, const TransformParams& params, const OverlayOptions& options) {
  const cv::Mat& rgb = frame_rgb(frame);
  const Eigen::Isometry3d T_model_camera = transform_from_params(params).inverse() * camera_pose(frame);
  const bool edges = options.mode == OverlayMode::Edges;
  RenderResult render;
  renderer_->render(rays_, T_model_camera, edges ? kRenderDepth : kRenderDepth | kRenderShading, &render);

  AlignmentView view;
  view.valid = valid_;
  KeyframeFeatures features;
  compute_edge_features(render.depth_mm, valid_, run_.edges, kNeedEdges, &features);
  view.rendered_edges = features.edges.clone();
  if (edges && options.target_edges) view.target_edges = target_edges(frame);

  const int W = rgb.cols, H = rgb.rows;
  view.overlay = rgb.clone();
  if (edges) {
    // Paint each preview edge pixel's block of frame pixels: the edges are few, the frame is large.
    const std::vector<int> cols = preview_pixel_runs(W, rays_.width_px), rows = preview_pixel_runs(H, rays_.height_px);
    for (int pv = 0; pv < rays_.height_px; ++pv) {
      const uint8_t* rendered = view.rendered_edges.ptr<uint8_t>(pv);
      const uint8_t* target = view.target_edges.empty() ? nullptr : view.target_edges.ptr<uint8_t>(pv);
      for (int pu = 0; pu < rays_.width_px; ++pu) {
        const bool r = rendered[pu] != 0, t = target && target[pu] != 0;
        if (!r && !t) continue;
        const cv::Vec3b colour = r && t ? kBothEdgesColour : r ? kRenderedEdgeColour : kTargetEdgeColour;
        for (int v = rows[pv]; v < rows[pv + 1]; ++v)
          for (int u = cols[pu]; u < cols[pu + 1]; ++u) view.overlay.at<cv::Vec3b>(v, u) = colour;
      }
    }
  } else {
    const double alpha = std::clamp(options.opacity, 0.0, 1.0);
    cv::Mat shading_full, shading_bgr;
    cv::resize(render.shading, shading_full, rgb.size(), 0, 0, cv::INTER_LINEAR);
    shading_full.convertTo(shading_full, CV_8U, 255.0);
    cv::cvtColor(shading_full, shading_bgr, cv::COLOR_GRAY2BGR);
    cv::addWeighted(rgb, 1.0 - alpha, shading_bgr, alpha, 0.0, view.overlay);
  }
  // Outside the scope there is nothing to align: black, as the video's own corners.
  if (!outside_mask_.empty()) view.overlay.setTo(cv::Scalar::all(0), outside_mask_);
  return view;
}

}  // namespace c3reg
