// `c3reg synth sequence`: a synthetic recording with a known ground-truth model transform, in the layout of the
// authors' public code (config, pose.txt at 63 Hz, rgb/, depth/, mask.png) plus gt.yaml, which registration never
// reads. Works on any tubular mesh, not only our phantoms.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "c3reg/plugin.h"
#include "c3reg/synth/trajectory.h"

namespace c3reg::synth {

struct SequenceSynthSettings {
  std::string mesh_path;        // OBJ in mm
  std::string centerline_path;  // "" = estimate the lumen's centreline from the mesh
  std::string out_dir;
  bool overwrite = false;
  TrajectoryType trajectory = TrajectoryType::Moderate;
  int frames = 200;
  uint64_t seed = 1;
  // Appearance. "heldout" is kept for the paper experiments (configs/paper/, `c3reg synth set`), as the paper
  // holds one appearance out of everything else.
  std::string texture = "mucosa_a";
  // Height of the Blinn-Phong highlight where the wet mucosa faces the scope's light; 0 = matte, as the colour
  // domain's Lambertian render models it (the highlights' rims are edges that render never has).
  double specular_strength = 0.6;
  // The optics' look, which a depth network trained on these frames must learn to see through. Smooth shading
  // interpolates vertex normals across faces (false: each face flat, as the frames were before 2026-12-22); the
  // vignetting darkens the image towards the scope mask's rim by this fraction (quadratic in the radius); the lens
  // blur is a Gaussian of this σ in pixels of a full-size (1350 px) frame, scaled with the image.
  bool smooth_shading = true;
  double vignetting = 0.3;
  double lens_blur_px = 1.0;
  // Also write the render's depth unmodified into depth_true/ (C3VD's 16-bit encoding), next to the network-like
  // depth/: training pairs for a depth network, and the reference its output is scored against.
  bool write_true_depth = false;
  // Also write edges/ as an edge-predicting network would (C3VDv3's layout, 0/255 PNGs of the frames' size): the
  // depth domain's own edges (default EdgeSettings) of the network-like depth/, taken at full size. So the edges
  // domain and the depth domain register from the same information on these sequences.
  bool write_edge_images = false;
  double frame_rate_hz = 30, pose_rate_hz = 63;
  double time_offset_s = 0;    // shift of the pose log against the video (what `c3reg sync` must find)
  // An error in the hand-eye calibration: the config's X is the true X times a rigid error of this rotation (about
  // a random axis through the camera) and translation (a random direction, camera frame), as a calibration that is
  // slightly off gives; gt.yaml keeps the true X. 0, 0 = the config holds the truth.
  double handeye_error_deg = 0, handeye_error_mm = 0;
  double image_scale = 1;      // 1 = the Olympus CF-HQ190L's 1350x1080
  double start_mm = -1;        // arc length where the camera starts; -1 = chosen from the seed
  double speed_mm_s = 6;       // along the lumen (the mean, with a stop-and-go profile)
  double stop_go_period_s = 0; // 0 = constant speed; else TrajectorySettings::stop_go_period_s
  // Perturbation of T_initial from T_gt, per Euler angle and per axis (uniform in ±[min, max], random sign).
  double perturb_rotation_min_deg = 2, perturb_rotation_max_deg = 4;
  double perturb_translation_min_mm = 2, perturb_translation_max_mm = 4;
  // Where the perturbation's rotation turns the model. The seen region (the centroid of every surface point the
  // camera sees over the video) is what a manual alignment of the paper's kind gets wrong by a few degrees, and it
  // makes a start's difficulty independent of where the mesh file puts its origin: a CT mesh's origin lies about
  // 500 mm from the colon, where 3° moves the seen region by 26 mm. "origin" keeps the old draw about the model's
  // origin, for comparison.
  enum class PerturbPivot { SeenRegion, ModelOrigin };
  PerturbPivot perturb_pivot = PerturbPivot::SeenRegion;
  // How the target depth imitates a network's output.
  double depth_scale_error = 0.15;  // per-frame global scale in [1 - e, 1 + e]
  double depth_distortion = 0.05;   // smooth low-frequency relative distortion amplitude
  double depth_noise_mm = 0.3;      // per-pixel noise
};

// Writes the sequence into out_dir (staged: it appears whole or not at all). Uses the registry's `omni` camera
// and `embree` renderer with their defaults.
void synthesize_sequence(const SequenceSynthSettings& settings, const Registry& registry, std::ostream& log);

TrajectoryType trajectory_from_name(const std::string& name);

// The size of the frames synthesize_sequence writes at `image_scale` (the registry's omni camera, scaled).
cv::Size synthetic_frame_size(const Registry& registry, double image_scale);

// Where in out_dir synthesize_sequence writes the video frames (its config's sequence.rgb_folder and rgb_pattern).
constexpr const char* kSynthRgbFolder = "rgb";
constexpr const char* kSynthRgbPattern = "%04d.png";
// Where it writes the true depth when SequenceSynthSettings::write_true_depth (same file names as rgb/).
constexpr const char* kSynthTrueDepthFolder = "depth_true";
// Where it writes the edge images when SequenceSynthSettings::write_edge_images (sequence.edges_folder's default).
constexpr const char* kSynthEdgesFolder = "edges";

}  // namespace c3reg::synth
