// A procedural colon segment (mm) for synthetic test data, since no real recording is reachable: a gently curved
// lumen with haustral folds between three teniae coli, sessile polyps and fine relief, plus a solid mucosa texture.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "c3reg/mesh.h"

namespace c3reg::synth {

struct PhantomSettings {
  uint64_t seed = 1;
  double length_mm = 150;   // arc length of the centreline
  int rings = 0;            // cross-sections along the length; 0 = auto, one every 0.35 mm
  int segments_around = 0;  // vertices per ring; 0 = auto (384, about 0.35 mm apart at a 21 mm radius)
  double min_radius_mm = 14, max_radius_mm = 28;  // range of the smooth base radius (before haustra and folds)
  double fold_spacing_min_mm = 20, fold_spacing_max_mm = 35;
  double fold_depth_min = 0.24, fold_depth_max = 0.36;  // fold height as a fraction of the local base radius
  double haustrum_bulge = 0.06;  // outward bulge between folds, fraction of the base radius
  int polyp_count = 1;           // sessile polyps, each 5-10 mm across
  double relief_mm = 0.25;       // amplitude of the multi-octave surface noise
};

// Rings × segments_around after resolving the automatic values.
struct PhantomGrid {
  int rings = 0;
  int segments_around = 0;
};
PhantomGrid phantom_grid(const PhantomSettings& s);

struct PhantomPolyp {
  double s_mm = 0;          // arc length of its centre along the centreline
  double angle_rad = 0;     // grid angle of its centre (see make_colon_phantom)
  double diameter_mm = 0;
  double height_mm = 0;     // how far it reaches into the lumen
  Eigen::Vector3d apex_mm = Eigen::Vector3d::Zero();  // its tip, model frame
};

// What the generator placed, for tests and for pointing synthetic cameras at something.
struct PhantomFeatures {
  std::vector<double> fold_s_mm;        // nominal arc length of each haustral fold
  std::vector<double> tenia_angle_rad;  // three grid angles, 120° apart, where the folds are interrupted
  std::vector<PhantomPolyp> polyps;
};
PhantomFeatures phantom_features(const PhantomSettings& s);

// The tube mesh. Layout: ring i (0..rings-1) lies at arc length s = length_mm * i / (rings - 1) in the plane
// normal to the centreline; vertex (i, j) has index i * segments_around + j and grid angle 2π j / segments_around
// measured in a rotation-minimising frame that follows the centreline. Ends are open.
// Orientation: seen from inside the lumen every face is counter-clockwise, so the right-hand normal
// (v1 - v0) × (v2 - v0) points INTO the lumen, towards the centreline. vertex_colors is left empty (see
// colon_texture). Deterministic for a seed on every standard library.
Mesh make_colon_phantom(const PhantomSettings& s);

// The exact centreline the mesh was built around, points evenly spaced by arc length about 1 mm apart, from
// s = 0 to s = length_mm inclusive.
std::vector<Eigen::Vector3d> phantom_centerline(const PhantomSettings& s);

// Names accepted by colon_texture, in order; "heldout" is reserved for evaluation and used by no other config.
const std::vector<std::string>& colon_texture_names();
// Solid 3-D mucosa texture at a model point (mm): pinkish base with slow shading, dark branching vessels and a few
// paler blotches. Linear RGB in [0, 1]. Throws Error for an unknown name, listing the valid ones.
Eigen::Vector3f colon_texture(const Eigen::Vector3f& p_model_mm, const std::string& texture_name);

}  // namespace c3reg::synth
