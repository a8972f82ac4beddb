// `c3reg export colmap|nerfstudio`: a rendergt folder handed to the tools people train NeRFs, Gaussian splats and
// depth networks with, in their own conventions (camera_conventions.h), so nobody converts poses by hand. The omni
// frames are resampled to a pinhole camera of a chosen field of view (UndistortMap: the image circle is not
// cropped to a rectangle inside it; what the omni camera does not see is masked), with the rendered depth and the
// scope mask beside them, and a point cloud of the observed surface sampled from that depth.
#pragma once

#include <ostream>
#include <string>

#include "c3reg/run_config.h"

namespace c3reg {

enum class ExportFormat { Colmap, Nerfstudio };

struct TrainingExportOptions {
  ExportFormat format = ExportFormat::Colmap;
  std::string gt_dir;   // a complete `c3reg rendergt` folder: pose.txt and NNNN_depth.tiff for each of its frames
  std::string out_dir;  // written whole or not at all; refused when it exists unless overwrite
  double fov_deg = 0;   // the pinhole camera: horizontal field of view over the full width, and size
  int width_px = 0, height_px = 0;
  long max_points = 100000;  // about this many surface points, on a pixel grid spread over the frames
  bool overwrite = false;
};

struct TrainingExportReport {
  int frames = 0;
  long points = 0;
  double seconds = 0;
};

// COLMAP: images/NNNN.png, masks/NNNN.png.png (COLMAP's mask naming), depth/NNNN.png, sparse/0/{cameras,images,
// points3D}.txt. nerfstudio: images/, depth/, masks/mask.png, transforms.json, sparse_pc.ply. Both: export.yaml
// (how it was made). Depth PNGs use C3VD's 16-bit encoding (0-100 mm over 0-65535). The frames are the gt folder's
// (the lines of its pose.txt); each must exist in the sequence `run` describes, at its camera's size.
TrainingExportReport run_training_export(const RunConfig& run, const Registry& registry,
                                         const TrainingExportOptions& options, std::ostream& log);

// The frame's file name in the exported folders: "0042.png".
std::string export_frame_name(int frame);

}  // namespace c3reg
