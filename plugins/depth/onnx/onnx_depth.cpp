// A depth network run through OpenCV DNN (see onnx_depth.h).
#include "onnx_depth.h"

#include <cmath>
#include <sstream>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgproc.hpp>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"

namespace c3reg {

namespace {

constexpr const char* kWhat = "depth_estimator onnx";

// The first line of an OpenCV exception's text: the rest is a source location and a stack of macros.
std::string opencv_reason(const cv::Exception& e) {
  std::string m = e.err.empty() ? std::string(e.what()) : e.err;
  const auto nl = m.find('\n');
  return nl == std::string::npos ? m : m.substr(0, nl);
}

// OpenCV's log level for as long as it lives, restored however the scope is left.
class LogLevelFor {
 public:
  explicit LogLevelFor(cv::utils::logging::LogLevel level) : before_(cv::utils::logging::setLogLevel(level)) {}
  ~LogLevelFor() { cv::utils::logging::setLogLevel(before_); }
  LogLevelFor(const LogLevelFor&) = delete;
  LogLevelFor& operator=(const LogLevelFor&) = delete;

 private:
  cv::utils::logging::LogLevel before_;
};

std::string shape_text(const cv::Mat& blob) {
  std::ostringstream s;
  for (int i = 0; i < blob.dims; ++i) s << (i ? "x" : "") << blob.size[i];
  return s.str();
}

}  // namespace

OnnxDepth::OnnxDepth(OnnxDepthSettings settings) : s_(std::move(settings)) {
  if (s_.input_width_px < 8 || s_.input_height_px < 8)
    fail(std::string(kWhat) + ": input " + std::to_string(s_.input_width_px) + "x" + std::to_string(s_.input_height_px) +
         " px: the network's input must be at least 8x8");
  if (s_.normalize != "unit" && s_.normalize != "imagenet")
    fail(std::string(kWhat) + ": normalize = \"" + s_.normalize + "\": expected unit or imagenet");
  if (s_.output != "depth" && s_.output != "inverse_relative")
    fail(std::string(kWhat) + ": output = \"" + s_.output + "\": expected depth or inverse_relative");
  if (!(s_.output_scale_mm > 0) || !std::isfinite(s_.output_scale_mm))
    fail(std::string(kWhat) + ": output_scale_mm must be a positive number");
}

std::string OnnxDepth::model_path(const KeyframeInput& keyframe) const {
  return join_path(keyframe.sequence_dir, s_.model);
}

void OnnxDepth::load(const std::string& path) const {
  // Checked on first use, not when made: a relative path needs the sequence's folder, and every component must be
  // constructible from its defaults (the conformance kit makes each one so) even where the shipped model is absent.
  if (s_.model.empty())
    fail(std::string(kWhat) + ": no model: set depth_estimator.model to an ONNX file (e.g. --set "
         "depth_estimator.model=depth.onnx, relative to the sequence config)");
  if (!path_exists(path)) fail(path + ": no such file (" + kWhat + ": model)");
  auto net = std::make_unique<cv::dnn::Net>();
  try {
    *net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    fail(path + ": not an ONNX model OpenCV can read (" + kWhat + "): " + opencv_reason(e));
  }
  if (net->empty()) fail(path + ": the ONNX model has no layers (" + kWhat + ")");
  net->setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net->setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  // Run it once on a blank frame of the configured size: a model that takes another input size or gives more than
  // one channel is refused here, by name, rather than on the first keyframe's numbers.
  const int size[] = {1, 3, s_.input_height_px, s_.input_width_px};
  cv::Mat blank(4, size, CV_32F, cv::Scalar(0));
  cv::Mat out;
  try {
    // OpenCV logs a failing layer's shapes to stderr before it throws; the error below says it once, by name.
    const LogLevelFor silent(cv::utils::logging::LOG_LEVEL_SILENT);
    net->setInput(blank);
    out = net->forward();
  } catch (const cv::Exception& e) {
    fail(path + ": the model does not run on a 1x3x" + std::to_string(s_.input_height_px) + "x" +
         std::to_string(s_.input_width_px) + " input (set depth_estimator.input_width_px and input_height_px to "
         "the network's input size): " + opencv_reason(e));
  }
  const bool one_channel = (out.dims == 4 && out.size[0] == 1 && out.size[1] == 1) ||
                           (out.dims == 3 && out.size[0] == 1) || out.dims == 2;
  if (!one_channel)
    fail(path + ": the model's output is " + shape_text(out) + "; a depth network gives one channel (1x1xHxW, "
         "1xHxW or HxW)");
  if (out.type() != CV_32F) fail(path + ": the model's output is not 32-bit float");
  net_ = std::move(net);
  loaded_path_ = path;
}

cv::Mat OnnxDepth::input_blob(const cv::Mat& bgr) const {
  cv::Mat resized, rgb;
  cv::resize(bgr, resized, cv::Size(s_.input_width_px, s_.input_height_px), 0, 0, cv::INTER_AREA);
  cv::cvtColor(resized, rgb, cv::COLOR_BGR2RGB);
  rgb.convertTo(rgb, CV_32FC3, 1.0 / 255.0);
  if (s_.normalize == "imagenet") {
    cv::subtract(rgb, cv::Scalar(0.485, 0.456, 0.406), rgb);
    cv::divide(rgb, cv::Scalar(0.229, 0.224, 0.225), rgb);
  }
  return cv::dnn::blobFromImage(rgb);  // HxWx3 -> 1x3xHxW, no further scaling
}

cv::Mat OnnxDepth::estimate(const KeyframeInput& keyframe) const {
  if (keyframe.rgb.type() != CV_8UC3)
    fail(keyframe.rgb_path + ": " + kWhat + " needs an 8-bit colour frame");
  const std::string path = model_path(keyframe);
  cv::Mat out;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!net_ || loaded_path_ != path) load(path);
    try {
      net_->setInput(input_blob(keyframe.rgb));
      out = net_->forward().clone();
    } catch (const cv::Exception& e) {
      fail(path + ": the model failed on " + keyframe.rgb_path + ": " + opencv_reason(e));
    }
  }
  const int h = out.size[out.dims - 2], w = out.size[out.dims - 1];  // 1x1xHxW, 1xHxW or HxW (load checked)
  cv::Mat net_out(h, w, CV_32F, out.ptr<float>());
  cv::Mat depth(h, w, CV_32F);
  const bool inverse = s_.output == "inverse_relative";
  const float scale = static_cast<float>(s_.output_scale_mm);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float v = net_out.at<float>(y, x);
      float d = inverse ? (v > 0 ? scale / v : 0.f) : v * scale;
      if (!std::isfinite(d) || d <= 0) d = 0;  // no depth: unknown, as the files estimator's code 0
      depth.at<float>(y, x) = d;
    }
  cv::Mat at_camera;
  // INTER_LINEAR up to the camera's size: area averaging only applies when shrinking.
  cv::resize(depth, at_camera, cv::Size(keyframe.width_px, keyframe.height_px), 0, 0,
             keyframe.width_px < w ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (!keyframe.mask.empty()) {
    if (keyframe.mask.size() != at_camera.size() || keyframe.mask.type() != CV_8U)
      fail("internal error: " + std::string(kWhat) + ": the mask is not the camera's size");
    at_camera.setTo(0, keyframe.mask == 0);
  }
  return at_camera;
}

}  // namespace c3reg
