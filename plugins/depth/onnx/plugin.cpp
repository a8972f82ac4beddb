// Adapter: registers the `onnx` depth estimator (a depth network run through OpenCV DNN).
#include <dlfcn.h>

#include <filesystem>

#include "c3reg/plugin.h"
#include "onnx_depth.h"

namespace {

// The network that ships with the plugin (models/README.md) is copied next to its library, in the build tree and
// when installed: found from the library's own path, so a relocated install finds it too.
constexpr const char* kShippedModel = "onnx_models/depth_pix2pix.onnx";

std::string shipped_model_path() {
  Dl_info info;
  if (dladdr(reinterpret_cast<void*>(&shipped_model_path), &info) == 0 || !info.dli_fname) return kShippedModel;
  return (std::filesystem::path(info.dli_fname).parent_path() / kShippedModel).lexically_normal().string();
}

void register_all(c3reg::Registry& r) {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::DepthEstimator;
  info.name = "onnx";
  info.doc = "Runs a depth network (an ONNX file) on each frame through OpenCV DNN: the frame is resized to the "
             "network's input, normalized, run, and its one-channel output turned into depth in mm at the "
             "camera's size, 0 outside the scope mask. The model is checked when first read: its input size and "
             "a single output channel.";
  info.params = {
      c3reg::ParamSpec::String("model", "", "the ONNX file, relative to the sequence config unless absolute; empty: "
                               "the network c3reg trained and ships (depth_pix2pix.onnx, beside this plugin)"),
      c3reg::ParamSpec::Int("input_width_px", 320, 8, 8192, "width of the network's input (px)"),
      c3reg::ParamSpec::Int("input_height_px", 256, 8, 8192, "height of the network's input (px)"),
      c3reg::ParamSpec::Choice("normalize", "unit", {"unit", "imagenet"},
                               "unit: RGB / 255; imagenet: then minus ImageNet's mean, over its std"),
      c3reg::ParamSpec::Choice("output", "depth", {"depth", "inverse_relative"},
                               "depth: depth = output x output_scale_mm; inverse_relative: depth = "
                               "output_scale_mm / output (relative inverse depth, e.g. Depth Anything V2)"),
      c3reg::ParamSpec::Double("output_scale_mm", 100.0, 1e-6, 1e6, "mm", "depth of output 1 (or its inverse)"),
  };
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    c3reg::OnnxDepthSettings s;
    s.model = p.get_string("model");
    if (s.model.empty()) s.model = shipped_model_path();
    s.input_width_px = p.get_int("input_width_px");
    s.input_height_px = p.get_int("input_height_px");
    s.normalize = p.get_string("normalize");
    s.output = p.get_string("output");
    s.output_scale_mm = p.get_double("output_scale_mm");
    return std::make_unique<c3reg::OnnxDepth>(s);
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("onnx", register_all)
