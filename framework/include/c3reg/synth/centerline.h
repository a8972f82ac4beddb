// Centrelines of tubular meshes (the phantom, or a CT colon segment): estimation from the surface, reading from a
// text file, and arc-length resampling. They place the synthetic cameras inside the lumen.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "c3reg/mesh.h"

namespace c3reg::synth {

// Centreline of a roughly tubular mesh, from one end to the other, resampled every spacing_mm (model units).
// Works for curved (U- or S-shaped) tubes: a first guess from geodesic level sets on the surface (measured from
// one open end) is refined by slicing the mesh with planes normal to the local tangent and taking the centroid of
// the cross-section loop that encloses the current point. Throws Error if the mesh is empty or not tube-like.
std::vector<Eigen::Vector3d> estimate_centerline(const Mesh& tube, double spacing_mm);

// One "x y z" point per line; blank lines and lines starting with '#' are skipped. Throws Error naming the file
// and line for a malformed line, and naming the file if it cannot be opened or holds fewer than two points.
std::vector<Eigen::Vector3d> read_centerline(const std::string& path);

// Points evenly spaced by arc length along the polyline, both ends kept: the step is the length divided by
// round(length / spacing_mm), so it is within half a step of spacing_mm. Duplicate points are tolerated.
std::vector<Eigen::Vector3d> resample_polyline(const std::vector<Eigen::Vector3d>& points, double spacing_mm);

// Arc length of a polyline.
double polyline_length(const std::vector<Eigen::Vector3d>& points);

// Mean over `points` of the distance to the nearest segment of `polyline` (a one-sided comparison measure).
double mean_distance_to_polyline(const std::vector<Eigen::Vector3d>& points,
                                 const std::vector<Eigen::Vector3d>& polyline);

}  // namespace c3reg::synth
