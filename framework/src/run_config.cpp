// Declaration and validation of the framework's config sections, and resolution of the chosen components.
#include "c3reg/run_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/feature_domain.h"
#include "c3reg/frame_pattern.h"
#include "c3reg/frame_source.h"
#include "c3reg/machine.h"
#include "c3reg/version.h"
#include "c3reg/loss.h"
#include "c3reg/optimizer.h"
#include "c3reg/setting_binding.h"
#include "c3reg/stage_schedule.h"

namespace c3reg {

namespace {
const char* kIdentity16 = "[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]";
const std::vector<std::string> kComponentSections = {"camera", "renderer", "depth_estimator", "loss", "optimizer"};
const std::vector<std::string> kTopLevelScalars = {"seed", "threads", "plugin_paths"};

// The measured schedule's settings for stage `stage` (stage_schedule.h), for each key its section does not set: so
// `optimizer: cmaes`, no optimizer at all and `--set optimizer.population=50` all keep the schedule of the rest.
void apply_stage_schedule(const YAML::Node& node, std::size_t stage, ComponentChoice* choice) {
  for (const auto& key_value : scheduled_optimizer_defaults(stage)) {
    const std::string& key = key_value.first;  // not a structured binding: clang refuses one captured by the lambda
    const std::string& value = key_value.second;
    if (node.IsMap() && node[key]) continue;
    const auto spec = std::find_if(choice->info->params.begin(), choice->info->params.end(),
                                   [&](const ParamSpec& p) { return p.name == key; });
    std::string canonical, why;
    if (spec == choice->info->params.end() || !parse_param_value(*spec, value, &canonical, &why))
      fail("internal error: the stage schedule's " + key + " = " + value + " does not fit " + choice->name + " " + why);
    choice->params.set(key, canonical);
  }
}

// Each framework section's settings, declared once (setting_binding.h): the schema below and the structs a run is
// read into both come from these, with the structs' member initializers as the defaults.
const SettingBindings<KeyframeSettings>& keyframe_bindings() {
  static const SettingBindings<KeyframeSettings> bindings = {
      bind_int(&KeyframeSettings::K, "K", 1, 10000, "number of keyframes"),
      bind_int(&KeyframeSettings::interval, "interval", 0, 100000000,
               "keyframe interval δ in frames; 0 = num_frames / K"),
      bind_int(&KeyframeSettings::first, "first", -1, 100000000,
               "index of the first keyframe; -1 = δ / 2 (select: interval)"),
      bind_choice(&KeyframeSettings::select, "select", {"interval", "edges"},
                  "interval: every δ-th frame (the paper); edges: one frame per window of num_frames / K, "
                  "chosen so that the keyframes' target edges together constrain in-plane shift, roll and "
                  "zoom best (D-optimal, keyframe_selection.h)"),
      bind_int(&KeyframeSettings::candidates_per_window, "candidates_per_window", 1, 100000,
               "select: edges: frames scored per window (each costs one target depth and its edges)"),
  };
  return bindings;
}

const SettingBindings<EdgeSettings>& edge_bindings() {
  static const SettingBindings<EdgeSettings> bindings = {
      bind_double(&EdgeSettings::sigma_px, "sigma_px", 0, 10, "px",
                  "Gaussian blur of the binary edges, in each stage's pixels"),
      bind_double(&EdgeSettings::canny_low, "canny_low", 0, 1e6, "",
                  "Canny low threshold (per-pixel derivative of log depth)"),
      bind_double(&EdgeSettings::canny_high, "canny_high", 0, 1e6, "", "Canny high threshold"),
      bind_int(&EdgeSettings::aperture, "aperture", 3, 7, "Sobel aperture (3, 5 or 7)"),
      bind_bool(&EdgeSettings::log_depth, "log_depth",
                "run Canny on log depth, so a per-frame scale error does not matter"),
      bind_double(&EdgeSettings::max_depth_mm, "max_depth_mm", 1, 1e5, "mm",
                  "depth is clamped here; no hit reads as this far"),
      bind_int(&EdgeSettings::border_erosion_px, "border_erosion_px", 0, 1000,
               "edges this close to the scope mask border are ignored"),
      bind_double(&EdgeSettings::intensity_canny_low, "intensity_canny_low", 0, 1e6, "",
                  "colour domain: Canny low threshold (per-pixel derivative of log linear intensity)"),
      bind_double(&EdgeSettings::intensity_canny_high, "intensity_canny_high", 0, 1e6, "",
                  "colour domain: Canny high threshold"),
  };
  return bindings;
}

const SettingBindings<RegistrationSettings>& registration_bindings() {
  static const SettingBindings<RegistrationSettings> bindings = {
      bind_double(&RegistrationSettings::rotation_bound_rad, "rotation_bound_rad", 1e-6, 3.2, "rad",
                  "± bound of each Euler angle about T_initial"),
      bind_double(&RegistrationSettings::translation_bound_mm, "translation_bound_mm", 1e-6, 1e4, "mm",
                  "± bound of each translation about T_initial"),
      bind_doubles(&RegistrationSettings::scales, "scales", default_scales_text(), -1, "",
                   "image scale of each stage (1 = full resolution); the default gives stage images about "
                   "169, 338 and 675 px wide at 1350 px (stage_schedule.h)"),
      bind_double(&RegistrationSettings::stage_shrink, "stage_shrink", 1e-3, 1, "",
                  "each later stage searches bounds × this about the last result"),
      bind_double(&RegistrationSettings::simplify_px, "simplify_px", 0, 10, "px",
                  "each stage renders the mesh simplified (meshoptimizer) so that no surface moves by more "
                  "than this many of the stage's pixels at the keyframes' nearest target depth; 0 = the full "
                  "mesh (depth domain only)"),
      bind_bool(&RegistrationSettings::write_overlays, "write_overlays",
                "write PNG overlays of target and rendered edges per keyframe"),
      bind_choice(&RegistrationSettings::domain, "domain", {"depth", "colour", "edges"},
                  "depth: edges of estimated vs rendered depth (the paper); colour: edges of the grey frame "
                  "vs a Lambertian render with the light at the camera (the paper's baseline); edges: the "
                  "frames' predicted edge images (sequence.edges_folder) vs edges of rendered depth (C3VDv3)"),
      bind_int(&RegistrationSettings::candidates, "candidates", 1, 20,
               "starts each later stage runs from: the best distinct points the stage before evaluated (no "
               "one inside another's box); the lowest loss wins. 1 = refine the previous stage's result only"),
      bind_choice(&RegistrationSettings::pivot, "pivot", {"cameras", "seen"},
                  "what a candidate's rotation turns about: the keyframe cameras' mean position, or the "
                  "centroid of the surface they see at the stage's centre (less trade-off between rotation "
                  "and translation)"),
      bind_double(&RegistrationSettings::face_fraction, "face_fraction", 0.5, 1, "",
                  "a stage whose result lies beyond this fraction of a bound ended at a face of its box"),
      bind_int(&RegistrationSettings::face_recentres, "face_recentres", 0, 20,
               "a stage that ends at a face is run again about its result, with the same bounds, up to this "
               "many times (a start outside the box, as a careless manual alignment gives)"),
      bind_choice(&RegistrationSettings::refine, "refine",
                  {"model", "model+handeye", "model+time_offset", "model+handeye+time_offset"},
                  "what the registration refines: the model transform alone, or after its stages, jointly "
                  "with the hand-eye X and/or the pose-log time offset (sequence.pose_start_time_s), over "
                  "keyframes spread through the whole video; result.yaml's refinement section has the refined "
                  "X and offset, their uncertainty and what the trajectory cannot observe, and rendergt uses them"),
      bind_int(&RegistrationSettings::refine_keyframes, "refine_keyframes", 3, 10000,
               "keyframes of the joint refinement, evenly from first to last frame"),
      bind_double(&RegistrationSettings::refine_scale, "refine_scale", 0, 1, "",
                  "image scale of the joint refinement; 0 = the last stage's"),
      bind_double(&RegistrationSettings::refine_rotation_bound_rad, "refine_rotation_bound_rad", 1e-6, 0.5, "rad",
                  "± bound of the joint refinement's angles: the model's about its result, the hand-eye "
                  "correction's about the config's X"),
      bind_double(&RegistrationSettings::refine_translation_bound_mm, "refine_translation_bound_mm", 1e-6, 100, "mm",
                  "± bound of the joint refinement's translations (model and hand-eye correction)"),
      bind_double(&RegistrationSettings::refine_time_bound_s, "refine_time_bound_s", 1e-6, 10, "s",
                  "± bound of the time offset about sequence.pose_start_time_s (after c3reg sync)"),
      bind_double(&RegistrationSettings::refine_min_observable, "refine_min_observable", 0, 1, "",
                  "a hand-eye or time parameter whose effect on the keyframe cameras the other parameters "
                  "reproduce but for this fraction is not observable from the trajectory: it is kept at the "
                  "config's value, and the result says so"),
  };
  return bindings;
}

const SettingBindings<QualitySettings>& quality_bindings() {
  static const SettingBindings<QualitySettings> bindings = {
      bind_bool(&QualitySettings::uncertainty, "uncertainty",
                "estimate each parameter's standard deviation at the result (block jackknife over image tiles "
                "of every keyframe, linearized with the loss's curvature)"),
      bind_int(&QualitySettings::uncertainty_tiles, "uncertainty_tiles", 2, 16,
               "the jackknife's blocks: tiles × tiles per keyframe image"),
      bind_double(&QualitySettings::uncertainty_step, "uncertainty_step", 0.01, 1, "",
                  "finite-difference step of the curvature, as a fraction of the last stage's bounds"),
      bind_double(&QualitySettings::edge_error_px, "edge_error_px", 0, 100, "px",
                  "the uncertainty's resolution term: a systematic misplacement of every rendered edge by this "
                  "much at the finest stage (what no spread within the data shows); 0: the loss's own calibrated "
                  "value (depth_gc 0.1, edge_product 0.2), or 0.2 for a loss that has none"),
      bind_bool(&QualitySettings::frame_scores, "frame_scores",
                "score the alignment of every frame of the video, not only the keyframes"),
      bind_double(&QualitySettings::frame_scale, "frame_scale", 0.01, 1, "", "image scale of the per-frame scores"),
      bind_int(&QualitySettings::frame_stride, "frame_stride", 1, 100000, "score every n-th frame"),
      bind_string(&QualitySettings::frame_loss, "frame_loss",
                  "the loss the frames are scored with: auto (depth_gc in the depth domain, the registration's "
                  "loss in the colour and edges domains) or a loss's name"),
      bind_double(&QualitySettings::frame_tolerance_deg, "frame_tolerance_deg", 1e-3, 90, "deg",
                  "a frame is suspect when its own loss would turn its camera by more than this"),
      bind_double(&QualitySettings::frame_tolerance_mm, "frame_tolerance_mm", 1e-3, 1e3, "mm",
                  "a frame is suspect when its own loss would shift its camera by more than this"),
      bind_double(&QualitySettings::max_rotation_3sigma_deg, "max_rotation_3sigma_deg", 0, 180, "deg",
                  "the verdict calls a rotation weakly constrained when 3σ exceeds this"),
      bind_double(&QualitySettings::max_translation_3sigma_mm, "max_translation_3sigma_mm", 0, 1e4, "mm",
                  "the verdict calls a translation weakly constrained when 3σ exceeds this"),
      bind_int(&QualitySettings::min_stage_image_px, "min_stage_image_px", 1, 100000,
               "the verdict names a stage whose image is smaller than this on its short side"),
  };
  return bindings;
}

}  // namespace

const std::vector<SectionSpec>& framework_sections() {
  static const std::vector<SectionSpec> sections = {
      {"sequence",
       "the recording: mesh, frames, pose log, hand-eye calibration and initial model transform",
       {ParamSpec::String("mesh", "model.obj", "triangle mesh of the phantom (Wavefront OBJ, mm)"),
        ParamSpec::String("rgb_folder", "rgb", "folder of the video frames, one image file each (or give video)"),
        ParamSpec::String("rgb_pattern", "%04d.png", "printf pattern of a frame's file name from its index"),
        ParamSpec::String("video", "",
                          "video file of the frames (mp4, avi, mkv: what OpenCV's FFMPEG reads), in place of "
                          "rgb_folder; its frame rate and frame count are the file's"),
        ParamSpec::String("mask", "mask.png", "scope mask (non-zero = image); empty = every pixel"),
        ParamSpec::String("edges_folder", "edges",
                          "registration.domain edges: folder of the predicted edge images, one per frame (C3VDv3's "
                          "edges/)"),
        ParamSpec::String("edges_pattern", "%04d.png", "printf pattern of an edge image's file name from its frame"),
        ParamSpec::Double("edges_threshold", 0.5, 1e-6, 1, "",
                          "a pixel of an edge image is an edge where it reaches this fraction of the image type's "
                          "full scale (255 or 65535)"),
        ParamSpec::String("pose_log", "pose.txt",
                          "robot pose log: time,16 values column-major per line (s, mm), or 16 values a frame"),
        ParamSpec::Choice("pose_log_order", "column_major", {"column_major", "row_major"},
                          "order of the pose log's 16 values: column_major (the authors' README) or row_major (what "
                          "the authors' PoseLog.cpp reads)"),
        ParamSpec::Double("frame_rate_hz", 30, 1e-3, 1e4, "Hz",
                          "video frame rate; with video: the file's when not given, else must agree with it (0.1 %)"),
        ParamSpec::Double("pose_start_time_s", 0, -1e9, 1e9, "s", "pose-log time of frame 0 (synchronization)"),
        ParamSpec::Int("num_frames", 0, 0, 100000000,
                       "frames in the video; 0 = count the files in rgb_folder, or the video file's frames"),
        ParamSpec::DoubleList("X", kIdentity16, 16, "mm", "hand-eye transform X, 4x4 row-major"),
        ParamSpec::DoubleList("A_cal", kIdentity16, 16, "mm", "robot pose kept from the calibration, 4x4 row-major"),
        ParamSpec::DoubleList("B_cal", kIdentity16, 16, "mm", "camera pose kept from the calibration, 4x4 row-major"),
        ParamSpec::DoubleList("initial_transform", "[0, 0, 0, 0, 0, 0]", 6, "rad, mm",
                              "T_initial: X-Y-Z Euler angles (R = Rz Ry Rx) and translation (C3VD modelTransform)")}},
      {"keyframes",
       "which frames are registered",
       binding_specs(keyframe_bindings())},
      {"edges",
       "Canny edges of depth, blurred with a normalized Gaussian (the paper's E(D))",
       binding_specs(edge_bindings())},
      {"registration",
       "the search: bounds about T_initial (scaled to the optimizer's unit box) and coarse-to-fine stages",
       binding_specs(registration_bindings())},
      {"quality",
       "the quality report of every registration: uncertainty, per-frame alignment scores and a verdict",
       binding_specs(quality_bindings())},
  };
  return sections;
}

std::string SequenceSettings::rgb_path(int frame) const {
  return join_path(join_path(dir, rgb_folder), frame_name(rgb_pattern, frame));
}

std::string SequenceSettings::edges_path(int frame) const {
  return join_path(join_path(dir, edges_folder), frame_name(edges_pattern, frame));
}

std::vector<int> KeyframeSettings::indices(int num_frames) const {
  int delta = interval > 0 ? interval : num_frames / K;
  if (delta < 1) fail("keyframes.K = " + std::to_string(K) + " is more than the " + std::to_string(num_frames) + " frames");
  int start = first >= 0 ? first : delta / 2;
  std::vector<int> out;
  for (int k = 0; k < K; ++k) out.push_back(start + k * delta);
  if (out.back() >= num_frames)
    fail("keyframes: the last keyframe (" + std::to_string(out.back()) + ") is past the last frame (" +
         std::to_string(num_frames - 1) + "); lower K, interval or first");
  return out;
}

std::vector<std::string> config_plugin_paths(const Config& config) {
  std::vector<std::string> out;
  YAML::Node node = config.root()["plugin_paths"];
  if (!node) return out;
  const std::string where = config.where("plugin_paths", node);
  if (node.IsScalar()) {
    try {
      node = YAML::Load("[" + node.Scalar() + "]");
    } catch (const YAML::Exception&) {
      node = YAML::Node();  // refused below, with the file and line rather than yaml-cpp's words about a list
    }
  }
  if (!node.IsSequence()) fail(where + ": 'plugin_paths' must be a list of folders");
  for (const auto& p : node) {
    if (!p.IsScalar()) fail(where + ": 'plugin_paths' must be a list of folders (names, not lists or mappings)");
    out.push_back(join_path(config.dir(), p.Scalar()));
  }
  return out;
}

RunConfig resolve_run_config(Config config, const Registry& registry) {
  RunConfig run;
  // Unknown top-level keys first: a misspelt section must never fall back to defaults.
  std::vector<std::string> known = kComponentSections;
  known.insert(known.end(), kTopLevelScalars.begin(), kTopLevelScalars.end());
  for (const auto& s : framework_sections()) known.push_back(s.name);
  for (const auto& kv : config.root()) {
    const std::string key = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      std::string near = nearest_name(key, known);
      fail(config.where(key, kv.first) + ": unknown section '" + key + "'" +
           (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
  }
  auto section = [&](const std::string& name) {
    for (const auto& s : framework_sections())
      if (s.name == name) return resolve_params(config, name, config.root()[name], s.params);
    fail("internal error: no section " + name);
  };
  const ParamSpec seed_spec = ParamSpec::Int("seed", 1, 0, 2147483647, "seed of every random process");
  const ParamSpec threads_spec = ParamSpec::Int("threads", 0, 0, 1024, "threads; 0 = all cores");
  {
    YAML::Node top(YAML::NodeType::Map);
    for (const char* k : {"seed", "threads"})
      if (config.root()[k]) top[k] = config.root()[k];
    Params p = resolve_params(config, "", top, {seed_spec, threads_spec});
    run.seed = p.get_int("seed");
    run.threads = static_cast<int>(p.get_int("threads"));
  }
  run.plugin_paths = config_plugin_paths(config);

  Params seq = section("sequence");
  SequenceSettings& s = run.sequence;
  s.dir = config.dir();
  s.mesh_path = join_path(s.dir, seq.get_string("mesh"));
  s.rgb_folder = seq.get_string("rgb_folder");
  s.rgb_pattern = seq.get_string("rgb_pattern");
  s.video_path = seq.get_string("video").empty() ? "" : join_path(s.dir, seq.get_string("video"));
  {
    // The frames come from exactly one place: a folder named as well as a video would leave one of them unread.
    const YAML::Node node = config.root()["sequence"];
    const YAML::Node video = node.IsMap() ? node["video"] : YAML::Node();
    for (const char* key : {"rgb_folder", "rgb_pattern"}) {
      const YAML::Node other = node.IsMap() ? node[key] : YAML::Node();
      if (!s.video_path.empty() && other)
        fail(config.where("sequence.video", video) + ": sequence.video and sequence." + key + " (" +
             config.where(std::string("sequence.") + key, other) + ") both say where the frames are; keep one");
    }
    if (s.video_path.empty() && s.rgb_folder.empty())
      fail(config.where("sequence.rgb_folder", node.IsMap() ? node["rgb_folder"] : YAML::Node()) +
           ": sequence.rgb_folder is empty and there is no sequence.video: say where the frames are");
  }
  if (!is_frame_index_pattern(s.rgb_pattern))
    fail(config.where("sequence.rgb_pattern", config.root()["sequence"]["rgb_pattern"]) + ": sequence.rgb_pattern = \"" +
         s.rgb_pattern + "\": " + kFramePatternRule);
  s.edges_folder = seq.get_string("edges_folder");
  s.edges_pattern = seq.get_string("edges_pattern");
  s.edges_threshold = seq.get_double("edges_threshold");
  if (!is_frame_index_pattern(s.edges_pattern))
    fail(config.where("sequence.edges_pattern", config.root()["sequence"]["edges_pattern"]) +
         ": sequence.edges_pattern = \"" + s.edges_pattern + "\": " + kFramePatternRule);
  s.mask_path = seq.get_string("mask").empty() ? "" : join_path(s.dir, seq.get_string("mask"));
  s.pose_log_path = join_path(s.dir, seq.get_string("pose_log"));
  s.pose_log_order = seq.get_string("pose_log_order") == "row_major" ? PoseMatrixOrder::RowMajor : PoseMatrixOrder::ColumnMajor;
  s.frame_rate_hz = seq.get_double("frame_rate_hz");
  s.pose_start_time_s = seq.get_double("pose_start_time_s");
  s.num_frames = static_cast<int>(seq.get_int("num_frames"));
  auto matrix = [&](const char* key) {
    return isometry_from_row_major(seq.get_doubles(key), config.where(std::string("sequence.") + key,
                                                                      config.root()["sequence"][key]) +
                                                             ": sequence." + key);
  };
  s.hand_eye.X = matrix("X");
  s.hand_eye.A_cal = matrix("A_cal");
  s.hand_eye.B_cal = matrix("B_cal");
  std::vector<double> init = seq.get_doubles("initial_transform");
  for (int i = 0; i < 6; ++i) s.initial_transform[i] = init[i];
  if (!s.video_path.empty()) resolve_video_sequence(config, &s);

  fill_settings(section("keyframes"), keyframe_bindings(), &run.keyframes);

  fill_settings(section("edges"), edge_bindings(), &run.edges);
  try {
    validate_edge_settings(run.edges);
  } catch (const Error& e) {
    fail(config.where("edges", config.root()["edges"]) + ": edges: " + e.what());
  }

  fill_settings(section("registration"), registration_bindings(), &run.registration);

  fill_settings(section("quality"), quality_bindings(), &run.quality);
  if (run.registration.scales.empty())
    fail(config.where("registration.scales", config.root()["registration"]["scales"]) +
         ": registration.scales needs at least one scale");
  for (double sc : run.registration.scales)
    if (!(sc > 0 && sc <= 1))
      fail(config.where("registration.scales", config.root()["registration"]["scales"]) +
           ": registration.scales: each scale must be in (0, 1], got " + std::to_string(sc));

  auto component = [&](ComponentKind kind, const std::string& section_path, const YAML::Node& node,
                       const std::string& fallback, ComponentChoice* choice) {
    choice->params = resolve_component(config, registry, kind, section_path, node, fallback, &choice->name);
    choice->info = registry.find(kind, choice->name);
    // The run's seed, and its thread count, reach every component that declares one, unless its section sets its
    // own: a component caps its own parallelism (the library sets nothing process-wide).
    bool own_seed = node.IsMap() && node["seed"];
    if (choice->params.has("seed") && !own_seed) choice->params.set("seed", std::to_string(run.seed));
    bool own_threads = node.IsMap() && node["threads"];
    if (choice->params.has("threads") && !own_threads && run.threads > 0)
      choice->params.set("threads", std::to_string(run.threads));
  };
  component(ComponentKind::Camera, "camera", config.root()["camera"], "omni", &run.camera);
  {
    // Frames and masks of the wrong size say where the size they were held to was set.
    const YAML::Node camera = config.root()["camera"];
    const YAML::Node width = camera.IsMap() ? camera["width_px"] : YAML::Node();
    run.sequence.camera_size_origin = "the camera's width_px x height_px, " + config.where("camera.width_px", width);
  }
  component(ComponentKind::Renderer, "renderer", config.root()["renderer"], "embree", &run.renderer);
  component(ComponentKind::DepthEstimator, "depth_estimator", config.root()["depth_estimator"], "files",
            &run.depth_estimator);
  component(ComponentKind::Loss, "loss", config.root()["loss"], "edge_product", &run.loss);
  // Only the depth domain's targets have depth for a loss to read; the objective refuses such a loss too, but only
  // once the data are loaded.
  const auto reads_depth = [](const Loss& l) { return ((l.needs() | l.target_needs()) & kNeedDepth) != 0; };
  const std::string& domain = run.registration.domain;
  const bool no_target_depth = !target_has_depth(feature_domain_from_name(domain));
  if (no_target_depth && reads_depth(*registry.create<Loss>(run.loss.name, run.loss.params)))
    fail(config.where("registration.domain", config.root()["registration"]["domain"]) + ": loss '" + run.loss.name +
         "' compares depth, which registration.domain '" + domain + "' does not have; choose an edge loss "
         "(edge_product, edge_ncc, edge_l1, edge_l2, edge_dice) or domain 'depth'");
  {
    const YAML::Node quality = config.root()["quality"];
    const YAML::Node node = quality.IsMap() ? quality["frame_loss"] : YAML::Node();
    std::string& name = run.quality.frame_loss;
    if (name == "auto") {
      const bool gc = !no_target_depth && registry.find(ComponentKind::Loss, "depth_gc");
      name = gc ? "depth_gc" : run.loss.name;
      run.quality.frame_loss_in_verdict = gc;
    } else {
      const ComponentInfo* info = registry.find(ComponentKind::Loss, name);
      if (!info)
        fail(config.where("quality.frame_loss", node) + ": quality.frame_loss: unknown loss '" + name +
             "'; expected auto or one of the loaded losses (c3reg plugins lists them)");
      std::unique_ptr<Loss> frame_loss;
      try {
        frame_loss = registry.create<Loss>(name, default_params(*info));
      } catch (const Error& e) {
        fail(config.where("quality.frame_loss", node) + ": quality.frame_loss: loss '" + name +
             "' cannot be made with its defaults (the frames' loss takes no parameters): " + e.what());
      }
      if (no_target_depth && reads_depth(*frame_loss))
        fail(config.where("quality.frame_loss", node) + ": quality.frame_loss: loss '" + name +
             "' compares depth, which registration.domain '" + domain + "' does not have; use an edge loss or auto");
    }
  }
  const YAML::Node optimizer = config.root()["optimizer"];
  const std::size_t n_stages = run.registration.scales.size();
  // A list of one is one optimizer for all stages, as a mapping is.
  run.optimizer_is_list = optimizer.IsSequence() && (optimizer.size() != 1 || n_stages == 1);
  if (run.optimizer_is_list && optimizer.size() != n_stages)
    fail(config.where("optimizer", optimizer) + ": 'optimizer' lists " + std::to_string(optimizer.size()) +
         " stages but registration.scales has " + std::to_string(n_stages) +
         "; give one optimizer per scale, or one for all (a mapping, or a list of one)");
  run.optimizer_stages.resize(n_stages);
  for (std::size_t i = 0; i < n_stages; ++i) {
    const std::string path = run.optimizer_is_list ? "optimizer." + std::to_string(i + 1) : "optimizer";
    const YAML::Node node = run.optimizer_is_list ? optimizer[i] : optimizer.IsSequence() ? optimizer[0] : optimizer;
    component(ComponentKind::Optimizer, path, node, "cmaes", &run.optimizer_stages[i]);
    if (run.optimizer_stages[i].name == kScheduledOptimizer) apply_stage_schedule(node, i, &run.optimizer_stages[i]);
    // Made once here, so a combination its constructor refuses (e.g. ceres' BFGS with ARMIJO) is a config error
    // now, not after the data are loaded or an earlier stage has run. Optimizers are cheap to make.
    try {
      registry.create<Optimizer>(run.optimizer_stages[i].name, run.optimizer_stages[i].params);
    } catch (const Error& e) {
      fail(config.where(path, node) + ": '" + path + "': " + e.what());
    }
  }
  run.config = std::move(config);
  return run;
}

YAML::Node run_provenance_yaml(const RunConfig& run) {
  YAML::Node n;
  n["c3reg_version"] = C3REG_VERSION;
  n["git_commit"] = C3REG_GIT_COMMIT;
  n["date_utc"] = utc_timestamp();
  n["machine"] = machine_summary();
  n["seed"] = run.seed;
  n["config_file"] = run.config.path();
  return n;
}

std::string resolved_config_text(const RunConfig& run, const YAML::Node& resolved) {
  return "# resolved config (" + run.config.path() + ", defaults filled in)\n" + yaml_text(resolved);
}

YAML::Node resolved_config_yaml(const RunConfig& run) {
  YAML::Node out(YAML::NodeType::Map);
  out["seed"] = run.seed;
  out["threads"] = run.threads;
  if (!run.plugin_paths.empty()) out["plugin_paths"] = run.plugin_paths;
  for (const auto& s : framework_sections())
    out[s.name] = params_to_yaml(resolve_params(run.config, s.name, run.config.root()[s.name], s.params), s.params);
  if (!run.sequence.video_path.empty()) {
    // What the video's header gave, so that the resolved config runs again as it is (and without the folder keys,
    // which a video's config may not name).
    out["sequence"]["frame_rate_hz"] = run.sequence.frame_rate_hz;
    out["sequence"]["num_frames"] = run.sequence.num_frames;
    out["sequence"].remove("rgb_folder");
    out["sequence"].remove("rgb_pattern");
  }
  auto component = [](const ComponentChoice& c) {
    YAML::Node node = params_to_yaml(c.params, c.info->params);
    node["plugin"] = c.name;
    return node;
  };
  out["camera"] = component(run.camera);
  out["renderer"] = component(run.renderer);
  out["depth_estimator"] = component(run.depth_estimator);
  out["loss"] = component(run.loss);
  // One mapping only when every stage runs the same: stages that took the schedule's settings differ, and the
  // resolved config must run again as it ran.
  bool same = true;
  for (const auto& stage : run.optimizer_stages)
    same = same && yaml_text(component(stage)) == yaml_text(component(run.optimizer_stages.front()));
  if (run.optimizer_is_list || !same) {
    for (const auto& stage : run.optimizer_stages) out["optimizer"].push_back(component(stage));
  } else {
    out["optimizer"] = component(run.optimizer_stages.front());
  }
  return out;
}

}  // namespace c3reg
