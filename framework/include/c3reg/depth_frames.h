// `c3reg depth`: the configured depth estimator's depth for every frame of a sequence (or a range), written in
// C3VD's 16-bit encoding, to look at, to score against a truth, and to register from later with `plugin: files`
// without running the network again.
#pragma once

#include <ostream>
#include <string>

#include "c3reg/plugin.h"
#include "c3reg/run_config.h"

namespace c3reg {

struct DepthFramesOptions {
  std::string out_dir;     // staged: it appears whole or not at all
  int first_frame = 0;
  int last_frame = -1;     // inclusive; -1 = the sequence's last frame
  bool overwrite = false;  // replace an existing out_dir (only once the new one is complete)
};

struct DepthFramesReport {
  int frames = 0;
  double mean_ms = 0, max_ms = 0;  // the estimator's time per frame (reading the frame excluded)
};

// Writes OUT/NNNN_depth.tiff (uint16, 65535 = 100 mm, 0 outside the scope mask and where the estimator has no
// depth) for each frame, and OUT/depth.yaml: the estimator and its resolved parameters, the frame range, the time
// per frame, version, machine and the resolved config, and the depth_estimator section that reads the folder back.
// The depth is the estimator's at the camera's size, as registration's keyframes get it. Error naming the frame (or
// the estimator) on failure, with nothing written.
DepthFramesReport write_estimated_depth(const RunConfig& run, const Registry& registry, const DepthFramesOptions& options,
                                        std::ostream& log);

}  // namespace c3reg
