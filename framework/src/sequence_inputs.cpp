// The scope mask and the frame count of a sequence, shared by registration and ground-truth rendering.
#include "c3reg/sequence_inputs.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/frame_pattern.h"
#include "c3reg/frame_source.h"
#include "c3reg/image_io.h"

namespace c3reg {

cv::Mat load_sequence_mask(const SequenceSettings& s, int width, int height) {
  if (s.mask_path.empty()) return cv::Mat();
  if (!path_exists(s.mask_path))
    fail(s.mask_path + ": no such file (the scope mask: `c3reg mask` makes it from the frames, or set sequence.mask: "
                       "\"\" to use every pixel)");
  cv::Mat mask = read_image(s.mask_path);
  if (mask.cols != width || mask.rows != height)
    fail(s.mask_path + ": mask is " + std::to_string(mask.cols) + "x" + std::to_string(mask.rows) + ", expected " +
         std::to_string(width) + "x" + std::to_string(height) + " (" + s.camera_size_origin + ")");
  if (mask.channels() == 3) cv::cvtColor(mask, mask, cv::COLOR_BGR2GRAY);
  if (mask.channels() == 4) cv::cvtColor(mask, mask, cv::COLOR_BGRA2GRAY);
  if (mask.depth() != CV_8U) mask.convertTo(mask, CV_8U, 1.0 / 257.0);
  return mask > 127;
}

std::shared_ptr<const CameraModel> camera_at_scale(std::shared_ptr<const CameraModel> camera, double scale) {
  if (scale == 1.0) return camera;
  return std::make_shared<ScaledCamera>(std::move(camera), scale);
}

cv::Mat mask_at_camera_size(const cv::Mat& mask, const CameraModel& camera) {
  if (mask.empty()) return mask;
  cv::Mat out;
  cv::resize(mask, out, cv::Size(camera.width_px(), camera.height_px()), 0, 0, cv::INTER_AREA);
  return out > 127;
}

cv::Mat image_at_camera_size(const cv::Mat& image, const CameraModel& camera) {
  if (image.cols == camera.width_px() && image.rows == camera.height_px()) return image;
  cv::Mat out;
  cv::resize(image, out, cv::Size(camera.width_px(), camera.height_px()), 0, 0, cv::INTER_AREA);
  return out;
}

cv::Mat estimate_target_depth(const DepthEstimator& estimator, const std::string& name, const KeyframeInput& in) {
  cv::Mat depth = estimator.estimate(in);
  if (depth.type() != CV_32F || depth.cols != in.width_px || depth.rows != in.height_px)
    fail("depth estimator '" + name + "' returned a " + std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
         " image for frame " + std::to_string(in.frame_index) + ", expected " + std::to_string(in.width_px) + "x" +
         std::to_string(in.height_px) + " float depth");
  return depth;
}

int sequence_frame_count(const SequenceSettings& s) {
  if (s.num_frames > 0) return s.num_frames;
  if (!s.video_path.empty()) return open_frame_source(s)->frame_count();
  int n = 0;
  while (path_exists(s.rgb_path(n))) ++n;
  if (n == 0) fail(s.rgb_path(0) + ": no such file (the first video frame; check sequence.rgb_folder and rgb_pattern)");
  // The frames are counted up to the first missing one: a later frame means a gap, not the end of the video.
  const std::string folder = parent_dir(s.rgb_path(0));
  const std::string file_pattern = std::filesystem::path(s.rgb_pattern).filename().string();
  int last = -1, later = 0;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const int index = frame_index_of_name(file_pattern, it->path().filename().string());
    if (index > n) last = std::max(last, index), ++later;
  }
  if (last > n)
    fail(s.rgb_path(n) + ": no such file, but " + std::to_string(later) + " later frame" + (later > 1 ? "s" : "") +
         " up to " + s.rgb_path(last) + " exist: a gap in the video frames (sequence.num_frames: 0 counts the " +
         "frames from 0; set sequence.num_frames: " + std::to_string(n) + " to use only those before the gap)");
  return n;
}

std::string sequence_frames_path(const SequenceSettings& s) {
  return s.video_path.empty() ? join_path(s.dir, s.rgb_folder) : s.video_path;
}

cv::Mat read_edge_map(const SequenceSettings& sequence, int frame, int width_px, int height_px) {
  const std::string path = sequence.edges_path(frame);
  if (!path_exists(path))
    fail(path + ": no such file (registration.domain edges reads frame " + std::to_string(frame) +
         "'s edge image from sequence.edges_folder and edges_pattern)");
  cv::Mat image = read_image(path);
  if (image.cols != width_px || image.rows != height_px)
    fail(path + ": edge image is " + std::to_string(image.cols) + "x" + std::to_string(image.rows) + ", expected " +
         std::to_string(width_px) + "x" + std::to_string(height_px) + " (" + sequence.camera_size_origin + ")");
  double full_scale = 0;
  if (image.depth() == CV_8U) full_scale = 255;
  else if (image.depth() == CV_16U) full_scale = 65535;
  else fail(path + ": edge image must be 8- or 16-bit (PNG), not another sample type");
  if (image.channels() == 3) cv::cvtColor(image, image, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, image, cv::COLOR_BGRA2GRAY);
  else if (image.channels() != 1) fail(path + ": edge image must be grey or colour, not " +
                                       std::to_string(image.channels()) + " channels");
  cv::Mat edge_map;
  cv::compare(image, sequence.edges_threshold * full_scale, edge_map, cv::CMP_GE);  // 0/255
  edge_map.convertTo(edge_map, CV_32F, 1.0 / 255.0);
  return edge_map;
}

std::vector<std::string> sequence_input_paths(const RunConfig& run) {
  const SequenceSettings& s = run.sequence;
  std::vector<std::string> paths = {run.config.path(), s.mesh_path, sequence_frames_path(s), s.mask_path,
                                    s.pose_log_path};
  if (run.registration.domain == "edges") paths.push_back(join_path(s.dir, s.edges_folder));
  if (run.depth_estimator.params.has("folder"))
    paths.push_back(join_path(s.dir, run.depth_estimator.params.get_string("folder")));
  return paths;
}

}  // namespace c3reg
