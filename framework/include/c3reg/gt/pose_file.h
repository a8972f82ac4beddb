// C3VD's pose.txt: one camera pose per frame, 16 comma-separated values: the 4x4 camera-to-world matrix (mm; camera
// axes x right, y down, z forward) flattened COLUMN-major, so values 13-15 are the camera's position. c3reg's "world"
// here is the mesh's own frame (the coordinates of the model OBJ), so a depth pixel turned into a point with its
// frame's pose lands on that mesh; README works through an example.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace c3reg::gt {

// Written whole under a temporary name and renamed (%.17g: reading gives back the same numbers).
void write_c3vd_pose_file(const std::string& path, const std::vector<Eigen::Isometry3d>& T_world_camera);
// Error "FILE:LINE: ..." on a line without 16 numbers or with a non-rigid matrix; "FILE: ..." when missing or empty.
std::vector<Eigen::Isometry3d> read_c3vd_pose_file(const std::string& path);

}  // namespace c3reg::gt
