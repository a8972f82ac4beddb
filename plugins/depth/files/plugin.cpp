// Adapter: registers the `files` depth estimator (target depth read from a folder of 16-bit frames).
#include <cstdio>

#include "c3reg/plugin.h"
#include "files_depth.h"

namespace {

void register_all(c3reg::Registry& r) {
  c3reg::ComponentInfo info;
  info.kind = c3reg::ComponentKind::DepthEstimator;
  info.name = "files";
  info.doc = "Reads keyframe i's target depth from FOLDER/PATTERN(i): a 16-bit single-channel PNG/TIFF of the "
             "camera's size, code 65535 = scale_mm (C3VD's encoding), e.g. GAN predictions made beforehand.";
  info.params = {
      c3reg::ParamSpec::String("folder", "depth", "folder of the depth frames, relative to the sequence config"),
      c3reg::ParamSpec::String("pattern", "%04d.png", "printf pattern of the file name from the frame index"),
      c3reg::ParamSpec::Double("scale_mm", 100.0, 1e-6, 1e6, "mm", "depth encoded by 65535 (C3VD: 100 mm)"),
  };
  info.create = [](const c3reg::Params& p) -> std::unique_ptr<c3reg::Component> {
    return std::make_unique<c3reg::FilesDepth>(p.get_string("folder"), p.get_string("pattern"),
                                               p.get_double("scale_mm"));
  };
  r.add(std::move(info));
}

}  // namespace

C3REG_DEFINE_PLUGIN("files", register_all)
