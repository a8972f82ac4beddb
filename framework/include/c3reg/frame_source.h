// Where a sequence's video frames come from: a folder of image files (sequence.rgb_folder, one file per frame) or
// one video file (sequence.video). Every job that reads frames reads them through a FrameSource, so the two behave
// the same: same sizes checked, same BGR frames, same errors naming the file.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "c3reg/config.h"
#include "c3reg/run_config.h"

namespace c3reg {

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Frames 0 .. frame_count() - 1 (sequence.num_frames when set).
  virtual int frame_count() const = 0;
  // The size frames are checked against: the camera's, or (opened without one) frame 0's.
  virtual cv::Size frame_size() const = 0;
  // The file's frame rate in Hz; 0 when the source does not say (a folder of images).
  virtual double frames_per_second() const = 0;
  // Frame `index` as CV_8UC3 (BGR, grey expanded) of frame_size(); Error naming the file (and the frame of a video)
  // when it is missing, unreadable or of another size. Safe to call from several threads.
  virtual cv::Mat read(int index) = 0;
  // What names frame `index` in messages and KeyframeInput::rgb_path: its file, or "VIDEO, frame N".
  virtual std::string frame_name(int index) const = 0;
};

// The sequence's frames, checked against width_px x height_px (the camera's size; 0 x 0 = frame 0's size, for jobs
// without a camera such as sync). Error when the video is missing, not a video, or its frames are another size.
std::unique_ptr<FrameSource> open_frame_source(const SequenceSettings& sequence, int width_px = 0, int height_px = 0);

// What a video file's header says, as OpenCV's FFMPEG backend (or its built-in MJPEG reader) reads it.
struct VideoHeader {
  int frame_count = 0;  // CAP_PROP_FRAME_COUNT: 0 when the container does not say
  double frames_per_second = 0;
  int width_px = 0, height_px = 0;
};
// Error naming the file when it is missing or no backend can open it as a video.
VideoHeader read_video_header(const std::string& path);

// For a sequence given as a video: checks sequence.frame_rate_hz and num_frames against the file's header and
// fills in what the config leaves out (resolve_run_config calls it, so every job sees the file's rate). The config's
// frame rate must agree with the file's within 0.1 %, else Error naming the config line: a wrong rate would shift
// every frame's pose-log time, and a silent choice between the two would hide that.
void resolve_video_sequence(const Config& config, SequenceSettings* sequence);

}  // namespace c3reg
