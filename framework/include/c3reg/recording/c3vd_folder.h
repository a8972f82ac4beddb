// The authors' working folder (DurrLab/C3VD README): DIR/config.ini, model.obj, pose.txt, mask.png, rgb/, depth/,
// read in place and turned into the c3reg config it stands for.
//
// config.ini holds one `key=value[,value...]` a line (whitespace is ignored, as the authors' parser does; lines
// starting with ';' or '#' are comments). Conventions, as the authors' code reads them:
//   - width, height, cx, cy, a0..a4, c, d, e: Scaramuzza's omnidirectional intrinsics, pixels 0-based (the values
//     the authors' renderer takes as they are). c3reg's omni camera has no a1 term; Scaramuzza's toolbox fixes it
//     at 0, and a non-zero a1 is refused rather than dropped.
//   - A_cal, B_cal, X (the README spells the first two Acal, Bcal): 16 values, a homogeneous 4x4 in column-major
//     order (glm::make_mat4), mm.
//   - modelTransform: rotations about X, Y, Z in radians, composed R = Rz·Ry·Rx, then the translation in mm:
//     exactly c3reg's initial_transform (c3reg/transform.h).
//   - poseStartTime: the pose-log time (s) of frame 0, c3reg's sequence.pose_start_time_s.
//   - Registration keys of the README, optional: deltaR (rad) and deltaT (mm), the ± bounds; popSize and sigma,
//     CMA-ES's population and initial step (taken as c3reg's sigma0, in the unit box: the authors' registration
//     code is unpublished); K, the number of keyframes.
//   - fps (optional, c3reg's own key): the video's frame rate; the authors' code has 30 built in.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "c3reg/config.h"

namespace c3reg {

struct C3vdIniEntry {
  std::vector<std::string> values;  // the comma-separated fields, whitespace removed
  int line = 0;                     // 1-based
};

// Every key of the file. Error "FILE:LINE: ..." on a line without '=', an empty key or a key given twice; "FILE:
// ..." when it is missing or unreadable.
std::map<std::string, C3vdIniEntry> read_c3vd_ini(const std::string& path);

// True when PATH is a folder holding config.ini, or is a file named config.ini.
bool is_c3vd_folder(const std::string& path);
// The folder of a C3VD PATH (the folder itself, or config.ini's folder).
std::string c3vd_folder_of(const std::string& path);

struct C3vdImport {
  std::string yaml;                              // the equivalent c3reg config, commented
  std::map<std::string, std::string> origins;   // dotted config key -> "DIR/config.ini:LINE" it came from
};

// Reads FOLDER/config.ini, checks every key (unknown: Error with the nearest name; missing: Error listing what is
// needed; wrong count, not a number, a non-rigid matrix: Error naming config.ini and the line) and the folder's
// files (the mesh, the pose log, the frames and how they are numbered), and writes the c3reg config. `paths_from`
// is the folder the written config's paths are relative to (FOLDER itself when read in place).
C3vdImport import_c3vd_folder(const std::string& folder, const std::string& paths_from);

// The folder read in place as a Config whose messages name config.ini's lines.
Config load_c3vd_folder(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace c3reg
