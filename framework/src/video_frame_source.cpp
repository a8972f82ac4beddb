// A video file behind FrameSource (sequence.video), read with OpenCV's videoio.
//
// Frames are decoded in order and never found by seeking: CAP_PROP_POS_FRAMES lands on the nearest key frame, or a
// frame or two off, for some codecs and containers (inter-frame codecs in MP4 with B-frames, variable frame rates),
// and a registration that read frame 1201 for frame 1200 would be wrong without a sign. A read ahead of the decoder
// decodes forward (grab() skips what is not asked for, the kCachedFrames frames before the asked one are decoded and
// kept); a read behind it reopens the file and decodes from frame 0. So jobs that read in order from several threads
// (undistort, the frame scores), whose reads may arrive a few frames out of order, never decode a frame twice. Every
// job reads in increasing order except `c3reg align`'s slider.
#include <cmath>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <mutex>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/frame_source.h"
#include "c3reg/image_io.h"

namespace c3reg {

namespace {

constexpr std::size_t kCachedFrames = 16;

// FFMPEG when OpenCV was built with it (Debian's is), else whichever backend takes the file (the built-in MJPEG
// reader opens MJPG .avi files without FFMPEG).
int preferred_backend() {
  for (const cv::VideoCaptureAPIs api : cv::videoio_registry::getStreamBackends())
    if (api == cv::CAP_FFMPEG) return cv::CAP_FFMPEG;
  return cv::CAP_ANY;
}

std::string stream_backend_names() {
  std::string names;
  for (const cv::VideoCaptureAPIs api : cv::videoio_registry::getStreamBackends())
    names += (names.empty() ? "" : ", ") + cv::videoio_registry::getBackendName(api);
  return names.empty() ? "none" : names;
}

void open_capture(const std::string& path, cv::VideoCapture* capture) {
  if (!path_exists(path)) fail(path + ": no such file (expected a video file: mp4, avi, mkv, ...)");
  if (!std::filesystem::is_regular_file(path)) fail(path + ": not a file (expected a video file: mp4, avi, mkv, ...)");
  // libavformat prints its own line ("moov atom not found", naming no file) for a file it cannot open; our Error
  // says it with the file's name, so its log is silenced unless the user asked for it.
  setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0);
  bool opened = false;
  try {
    opened = capture->open(path, preferred_backend());
  } catch (const cv::Exception& e) {
    fail(path + ": cannot open as a video: " + e.what());
  }
  if (!opened)
    fail(path + ": not a video OpenCV can read (backends: " + stream_backend_names() +
         "; expected a video file such as H.264 in mp4 or MJPG in avi)");
}

VideoHeader header_of(const std::string& path, cv::VideoCapture& capture) {
  VideoHeader h;
  const double count = capture.get(cv::CAP_PROP_FRAME_COUNT);
  h.frame_count = std::isfinite(count) && count > 0 && count < 2e9 ? static_cast<int>(std::lround(count)) : 0;
  const double fps = capture.get(cv::CAP_PROP_FPS);
  h.frames_per_second = std::isfinite(fps) && fps > 0 ? fps : 0;
  h.width_px = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  h.height_px = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (h.width_px <= 0 || h.height_px <= 0) fail(path + ": the video does not say its frame size");
  return h;
}

class VideoFrameSource : public FrameSource {
 public:
  VideoFrameSource(const SequenceSettings& sequence, int width_px, int height_px) : path_(sequence.video_path) {
    open_capture(path_, &capture_);  // kept: the first read decodes from it, at frame 0
    const VideoHeader header = header_of(path_, capture_);
    fps_ = header.frames_per_second;
    const cv::Size file_size(header.width_px, header.height_px);
    // sequence.num_frames is the header's count or fewer (resolve_video_sequence); a hand-made SequenceSettings
    // without it takes the header's.
    count_ = sequence.num_frames > 0 ? sequence.num_frames : header.frame_count;
    if (count_ <= 0) fail(path_ + ": the video does not say how many frames it has; set sequence.num_frames");
    if (width_px > 0 && height_px > 0) {
      size_ = cv::Size(width_px, height_px);
      if (file_size != size_)
        fail(path_ + ": frame is " + std::to_string(file_size.width) + "x" + std::to_string(file_size.height) +
             ", expected " + std::to_string(width_px) + "x" + std::to_string(height_px) + " (" +
             sequence.camera_size_origin + ")");
    } else {
      size_ = file_size;
    }
  }
  int frame_count() const override { return count_; }
  cv::Size frame_size() const override { return size_; }
  double frames_per_second() const override { return fps_; }
  std::string frame_name(int index) const override { return path_ + ", frame " + std::to_string(index); }

  cv::Mat read(int index) override {
    if (index < 0 || index >= count_)
      fail(frame_name(index) + ": outside the video's frames 0 to " + std::to_string(count_ - 1));
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [i, frame] : cache_)
      if (i == index) return frame.clone();
    if (!capture_.isOpened() || index < next_) {
      capture_.release();
      open_capture(path_, &capture_);
      next_ = 0;
    }
    for (; next_ + static_cast<int>(kCachedFrames) <= index; ++next_)
      if (!capture_.grab()) fail_ended();
    while (next_ <= index) decode_next();  // the frames just before `index` too: another thread may ask for them
    return cache_.back().second.clone();
  }

 private:
  // Decodes frame next_ into the cache.
  void decode_next() {
    cv::Mat frame;
    if (!capture_.read(frame) || frame.empty()) fail_ended();
    if (frame.cols != size_.width || frame.rows != size_.height)
      fail(frame_name(next_) + ": frame is " + std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
           ", but the video's first frames are " + std::to_string(size_.width) + "x" + std::to_string(size_.height));
    cache_.emplace_back(next_, as_bgr8(frame, frame_name(next_)));
    if (cache_.size() > kCachedFrames) cache_.pop_front();
    ++next_;
  }

  [[noreturn]] void fail_ended() const {
    fail(frame_name(next_) + ": the video ends (or cannot be decoded) here, though it was taken to have " +
         std::to_string(count_) + " frames; set sequence.num_frames: " + std::to_string(next_) +
         " to use the frames before it");
  }

  std::string path_;
  int count_ = 0;
  double fps_ = 0;
  cv::Size size_;
  std::mutex mutex_;
  cv::VideoCapture capture_;
  int next_ = 0;  // the frame the decoder gives next
  std::deque<std::pair<int, cv::Mat>> cache_;
};

}  // namespace

VideoHeader read_video_header(const std::string& path) {
  cv::VideoCapture capture;
  open_capture(path, &capture);
  return header_of(path, capture);
}

std::unique_ptr<FrameSource> open_video_frame_source(const SequenceSettings& sequence, int width_px, int height_px) {
  return std::make_unique<VideoFrameSource>(sequence, width_px, height_px);
}

void resolve_video_sequence(const Config& config, SequenceSettings* s) {
  const YAML::Node seq = config.root()["sequence"];
  const std::string where_video = config.where("sequence.video", seq["video"]);
  VideoHeader h;
  try {
    h = read_video_header(s->video_path);
  } catch (const Error& e) {
    fail(std::string(e.what()) + " (sequence.video, " + where_video + ")");
  }
  const YAML::Node rate = seq["frame_rate_hz"];
  if (h.frames_per_second > 0) {
    if (rate && std::fabs(s->frame_rate_hz - h.frames_per_second) > 1e-3 * h.frames_per_second)
      fail(config.where("sequence.frame_rate_hz", rate) + ": sequence.frame_rate_hz = " +
           number_text(s->frame_rate_hz, 10) + " Hz, but " + s->video_path + " says " +
           number_text(h.frames_per_second, 10) + " Hz: remove sequence.frame_rate_hz to use the file's rate, or, if "
           "the file's is wrong, write the right one into the file (ffmpeg -r RATE -i IN -c copy OUT)");
    s->frame_rate_hz = h.frames_per_second;  // the file's: where the two agree, its digits are the exact ones
  } else if (!rate) {
    fail(where_video + ": " + s->video_path + " does not say its frame rate; set sequence.frame_rate_hz");
  }
  if (h.frame_count <= 0) {
    if (s->num_frames == 0)
      fail(where_video + ": " + s->video_path + " does not say how many frames it has; set sequence.num_frames");
  } else if (s->num_frames > h.frame_count) {
    fail(config.where("sequence.num_frames", seq["num_frames"]) + ": sequence.num_frames = " +
         std::to_string(s->num_frames) + ", but " + s->video_path + " has " + std::to_string(h.frame_count) +
         " frames");
  } else if (s->num_frames == 0) {
    s->num_frames = h.frame_count;
  }
}

}  // namespace c3reg
