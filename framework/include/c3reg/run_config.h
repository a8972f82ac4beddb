// The resolved config of a run: the framework's own sections (sequence, keyframes, edges, registration) and the
// five chosen components with their validated parameters. Everything is checked here, before any data is loaded.
#pragma once

#include <string>
#include <vector>

#include "c3reg/config.h"
#include "c3reg/edges.h"
#include "c3reg/hand_eye.h"
#include "c3reg/params.h"
#include "c3reg/plugin.h"
#include "c3reg/pose_log.h"
#include "c3reg/transform.h"

namespace c3reg {

struct SequenceSettings {
  std::string dir;  // folder of the config file; relative paths below are resolved against it
  std::string mesh_path, rgb_folder, rgb_pattern, mask_path, pose_log_path;
  std::string edges_folder = "edges", edges_pattern = "%04d.png";  // registration.domain edges (edges_path)
  double edges_threshold = 0.5;  // fraction of the edge image's full scale from which a pixel is an edge
  std::string video_path;  // sequence.video resolved; empty = the frames are files in rgb_folder (frame_source.h)
  PoseMatrixOrder pose_log_order = PoseMatrixOrder::ColumnMajor;
  double frame_rate_hz = 30;  // of a video: the file's (resolve_video_sequence)
  double pose_start_time_s = 0;  // pose-log time of frame 0 (the video/pose-log synchronization offset)
  int num_frames = 0;
  HandEye hand_eye;
  TransformParams initial_transform = TransformParams::Zero();  // T_initial (world <- model), C3VD convention
  std::string camera_size_origin = "the camera's size";  // for errors: where the frames' expected size was set

  std::string rgb_path(int frame) const;
  std::string edges_path(int frame) const;  // the frame's predicted edge image
  // The pose log as every job reads it: in pose_log_order, and an untimed log (16 values a line) at frame_rate_hz.
  PoseLog read_pose_log() const { return PoseLog(pose_log_path, pose_log_order, frame_rate_hz); }
  double frame_time_s(int frame) const { return pose_start_time_s + frame / frame_rate_hz; }
};

struct KeyframeSettings {
  int K = 5;
  int interval = 0;  // δ in frames; 0 = num_frames / K
  int first = -1;    // first keyframe; -1 = δ / 2, centring the K keyframes in the sequence
  std::string select = "interval";  // "interval" (indices() below) or "edges" (choose_keyframes, sequence_inputs.h)
  int candidates_per_window = 8;    // select: edges
  // The interval keyframes; Error if they do not fit in the sequence.
  std::vector<int> indices(int num_frames) const;
};

struct RegistrationSettings {
  double rotation_bound_rad = 0.1;    // ± about T_initial, per Euler angle (the paper)
  double translation_bound_mm = 7.5;  // ± about T_initial, per axis (the paper)
  std::vector<double> scales;         // coarse-to-fine image scales, one optimizer stage each
  double stage_shrink = 0.25;         // bounds of each later stage = previous stage's × this, about its result
  double simplify_px = 0;             // per-stage mesh simplification bound, in stage pixels (0 = full mesh)
  bool write_overlays = true;
  std::string domain = "depth";       // FeatureDomain name: "depth" (the paper's method), "colour" (its baseline), "edges"
  int candidates = 1;                 // starts of each later stage (stage_candidates.h)
  std::string pivot = "cameras";      // RotationPivot name: "cameras" or "seen" (edge_objective.h)
  double face_fraction = 0.95;        // |x_i| beyond this fraction of the bound: the stage ended at a face
  int face_recentres = 2;             // re-runs of a stage about its result when it ends at a face
  // After the model-only stages, optionally a joint search of the model transform with the hand-eye X and the
  // pose-log time offset (camera_refinement.h, refinement_stage.h).
  std::string refine = "model";       // "model" (none) | "model+handeye" | "model+time_offset" | "model+handeye+time_offset"
  int refine_keyframes = 12;          // spread over the whole video: drift shows only across time
  double refine_scale = 0;            // image scale of the joint search; 0 = the last stage's
  double refine_rotation_bound_rad = 0.035;  // ± of the model's and the hand-eye correction's angles
  double refine_translation_bound_mm = 3;    // ± of their translations
  double refine_time_bound_s = 0.2;          // ± of the time offset
  double refine_min_observable = 0.1;        // a camera parameter less observable than this is kept, not searched
  bool refines_handeye() const { return refine.find("handeye") != std::string::npos; }
  bool refines_time_offset() const { return refine.find("time_offset") != std::string::npos; }
};

// The quality report (framework/include/c3reg/quality/): what says whether a registration can be trusted.
struct QualitySettings {
  bool uncertainty = true;
  int uncertainty_tiles = 4;      // jackknife blocks per keyframe: tiles × tiles
  double uncertainty_step = 0.5;  // curvature step, fraction of the last stage's bounds
  double edge_error_px = 0;       // the resolution term's systematic edge error; 0: the loss's calibrated value (docs/results.md, "Calibrating the uncertainty")
  bool frame_scores = true;
  double frame_scale = 0.25;
  int frame_stride = 1;
  double frame_tolerance_deg = 0.5, frame_tolerance_mm = 0.5;  // FrameScoreSettings
  // The loss the frames are scored with; "auto" is resolved when the config is read (resolve_run_config): depth_gc
  // in the depth domain, whose own minimum stays at a well-aligned frame's pose, and the registration's loss in the
  // colour domain. The edge product's per-frame minimum lies off the truth along the viewing axis and the roll, so
  // it flagged 16-60 % of the frames of well-registered runs (docs/results.md).
  std::string frame_loss = "auto";
  // Not a key: false when "auto" had to fall back to the registration's loss (the colour domain, or no depth_gc
  // loaded), whose per-frame test is unmeasured; the frames are still scored, but the verdict leaves them out.
  bool frame_loss_in_verdict = true;
  double max_rotation_3sigma_deg = 0.5, max_translation_3sigma_mm = 0.5;
  int min_stage_image_px = 48;
};

struct ComponentChoice {
  std::string name;
  Params params;
  const ComponentInfo* info = nullptr;
};

struct RunConfig {
  Config config;
  SequenceSettings sequence;
  KeyframeSettings keyframes;
  EdgeSettings edges;
  RegistrationSettings registration;
  QualitySettings quality;
  ComponentChoice camera, renderer, depth_estimator, loss;
  // One optimizer per stage of registration.scales: `optimizer:` is one component (every stage) or a list with one
  // entry per scale, so "global, then local" (e.g. CMA-ES with 100 samples, then a smaller or local search) is config.
  std::vector<ComponentChoice> optimizer_stages;
  bool optimizer_is_list = false;
  long seed = 1;
  int threads = 0;
  std::vector<std::string> plugin_paths;
};

// The framework's own sections, for validation and for `c3reg plugins`.
struct SectionSpec {
  std::string name, doc;
  std::vector<ParamSpec> params;
};
const std::vector<SectionSpec>& framework_sections();

// Plugin folders named by the config (plugin_paths:), resolved against the config's folder.
std::vector<std::string> config_plugin_paths(const Config& config);
// Validates the whole config against the framework's sections and the registry's components.
RunConfig resolve_run_config(Config config, const Registry& registry);
// The resolved config (every default filled in), as written beside each result.
YAML::Node resolved_config_yaml(const RunConfig& run);
// A dry run's first block: "# resolved config (FILE, defaults filled in)" and that config as written (yaml_text).
std::string resolved_config_text(const RunConfig& run, const YAML::Node& resolved);
// Where a result of this run came from: c3reg_version, git_commit, date_utc, machine, seed, config_file.
YAML::Node run_provenance_yaml(const RunConfig& run);

}  // namespace c3reg
