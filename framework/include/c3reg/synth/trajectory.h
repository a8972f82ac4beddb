// Synthetic endoscope paths inside a lumen, as functions of time: camera poses T_model_camera (camera x right,
// y down, z forward along the lumen) for the synthetic recordings.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "c3reg/mesh.h"

namespace c3reg::synth {

enum class TrajectoryType {
  Simple,    // on the centreline, advancing, orientation fixed to the lumen direction at the start
  Moderate,  // helix around the centreline, orientation following the centreline tangent
  Complex,   // the helix plus pitch and yaw oscillations about the camera's x and y axes
};

struct TrajectorySettings {
  uint64_t seed = 1;              // draws the helix phase and the oscillation phases
  double speed_mm_s = 10;         // along the centreline
  double start_offset_mm = 10;    // arc length along the centreline at time 0
  double helix_radius_fraction = 0.3;  // orbit radius as a fraction of the local lumen radius
  double helix_period_s = 4;      // time for one orbit
  double pitch_yaw_amplitude_deg = 10;
  double pitch_period_s = 2.3, yaw_period_s = 3.1;
  // The orbit radius is also capped at (1 - fold_reach) * r - min_wall_clearance_mm, because lumen_radius_mm is a
  // median and haustral folds reach further in; a lumen narrower than that is refused.
  double min_wall_clearance_mm = 4;
  double fold_reach = 0.3;
  // 0 = constant speed. Otherwise the whole motion (advance, orbit, oscillations) runs on a warped clock whose
  // rate is 1 - cos(2πt/P + a)/2 - cos(2πt/(gP) + b)/2 (P this period, g the golden ratio, phases a and b from
  // the seed): the speed swings between (nearly) 0 and twice its mean, like a robot accelerating between
  // programmed poses, and since the two periods are incommensurate no stretch of it repeats (so a time shift is
  // recognisable).
  double stop_go_period_s = 0;
};

// Camera pose at each time (seconds; any order, need not start at 0). The pose depends only on the time and the
// settings, never on the other times requested. The centreline must be ordered from the start of the path;
// lumen_radius_mm has one value per centreline point. Throws Error if a time puts the camera beyond the
// centreline's ends, the inputs disagree in size, or a setting is out of range.
std::vector<Eigen::Isometry3d> make_trajectory(const std::vector<Eigen::Vector3d>& centerline,
                                               const std::vector<double>& lumen_radius_mm, TrajectoryType type,
                                               const std::vector<double>& times_s, const TrajectorySettings& s);

// Per centreline point, the median distance to the mesh vertices for which it is the nearest centreline point
// (points that no vertex claims take their neighbour's value).
std::vector<double> estimate_lumen_radius(const Mesh& mesh, const std::vector<Eigen::Vector3d>& centerline);

// The speed benchmarks' camera: a simple trajectory's pose `fraction` of the way along the lumen, looking down it.
// centerline_path: a centreline file (read_centerline), or "" to estimate one from the mesh.
Eigen::Isometry3d pose_down_lumen(const Mesh& mesh, const std::string& centerline_path, double fraction = 0.4);

}  // namespace c3reg::synth
