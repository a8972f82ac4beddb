// The ground-truth job: check every input, then render the frames in batches (parallel over frames), each frame's
// files written whole under temporary names; pose.txt, the coverage map and rendergt.yaml complete the folder.
#include "c3reg/gt/rendergt.h"

#include <omp.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>

#include "c3reg/atomic_file.h"
#include "c3reg/c3vd_codec.h"
#include "c3reg/config.h"
#include "c3reg/camera_model.h"
#include "c3reg/error.h"
#include "c3reg/file_hash.h"
#include "c3reg/gt/exr_io.h"
#include "c3reg/gt/optical_flow.h"
#include "c3reg/gt/pose_file.h"
#include "c3reg/image_io.h"
#include "c3reg/machine.h"
#include "c3reg/mesh.h"
#include "c3reg/output_folder.h"
#include "c3reg/parallel_for.h"
#include "c3reg/pose_log.h"
#include "c3reg/progress.h"
#include "c3reg/ray_table.h"
#include "c3reg/refinement_stage.h"
#include "c3reg/renderer.h"
#include "c3reg/sequence_inputs.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"
#include "c3reg/version.h"

namespace c3reg::gt {

namespace {

constexpr const char* kRecordName = "rendergt.yaml";

// The files of one frame, in the order they are written.
std::vector<std::string> frame_files(int frame, bool exr) {
  std::vector<std::string> names = {frame_file_name(frame, "depth.tiff"), frame_file_name(frame, "normals.tiff")};
  if (frame > 0) names.push_back(frame_file_name(frame, "flow.tiff"));  // C3VD: the first frame has no flow
  names.push_back(frame_file_name(frame, "occlusion.png"));
  names.push_back(frame_file_name(frame, "diffuse.png"));
  if (exr) {
    names.push_back(frame_file_name(frame, "depth.exr"));
    names.push_back(frame_file_name(frame, "normals.exr"));
    if (frame > 0) names.push_back(frame_file_name(frame, "flow.exr"));
  }
  return names;
}

bool frame_complete(const std::string& dir, int frame, bool exr) {
  std::error_code ec;
  for (const auto& name : frame_files(frame, exr))
    if (!std::filesystem::is_regular_file(join_path(dir, name), ec)) return false;
  return true;
}

// What decides the frames' content: an earlier render with other settings must not be resumed into.
YAML::Node render_settings(const RunConfig& run, const YAML::Node& resolved, const Eigen::Isometry3d& T_world_model,
                           int num_frames, const RenderGtOptions& options) {
  YAML::Node s;
  s["T_world_model_row_major"] = matrix_row_major(T_world_model);
  s["T_world_model_row_major"].SetStyle(YAML::EmitterStyle::Flow);
  s["frames"] = num_frames;
  s["sequence"] = resolved["sequence"];
  s["camera"] = resolved["camera"];
  s["renderer"] = run.renderer.name;
  s["exr"] = options.exr;
  s["occlusion_range_mm"] = options.occlusion_range_mm;
  // The files the frames are made from, by content: a resume after the mesh was edited must not mix two meshes.
  s["inputs"]["mesh"] = file_content_hash(run.sequence.mesh_path);
  s["inputs"]["pose_log"] = file_content_hash(run.sequence.pose_log_path);
  if (!run.sequence.mask_path.empty()) s["inputs"]["mask"] = file_content_hash(run.sequence.mask_path);
  return s;
}

// The first key whose value differs, down to a leaf ("inputs.mesh"), for the message.
std::string first_difference(const YAML::Node& a, const YAML::Node& b) {
  for (const auto& kv : a) {
    const std::string key = kv.first.as<std::string>();
    if (b.IsMap() && b[key] && yaml_text(kv.second) == yaml_text(b[key])) continue;
    if (kv.second.IsMap() && b.IsMap() && b[key] && b[key].IsMap()) return key + "." + first_difference(kv.second, b[key]);
    return key;
  }
  return "?";
}

// Refuses a folder that holds something else, or an earlier render made with other settings (unless overwriting).
// Returns the earlier render's record (a null node when there is none).
YAML::Node check_output_folder(const std::string& dir, const YAML::Node& settings, bool overwrite) {
  if (!path_exists(dir)) return YAML::Node();
  const std::string record = join_path(dir, kRecordName);
  if (!path_exists(record)) {
    if (!std::filesystem::is_directory(dir))
      fail(dir + ": exists and is not a folder (rendergt writes a folder of frames)");
    if (std::filesystem::is_empty(dir)) return YAML::Node();
    if (!overwrite)
      fail(dir + ": exists, is not empty and holds no " + kRecordName +
           ", so it is not an earlier rendergt output to resume; choose another --out");
    if (!is_c3reg_output(dir))
      fail(dir + ": is not a folder c3reg wrote (it holds neither " + kRecordName + " nor " + kOutputMarkerName +
           "), so --overwrite does not write into it; choose another --out");
    return YAML::Node();
  }
  const YAML::Node earlier = load_yaml_file(record, "record of the earlier render");
  if (yaml_text(earlier["settings"]) != yaml_text(settings) && !overwrite)
    fail(record + ": this folder holds ground truth rendered with other settings ('" +
         first_difference(settings, earlier["settings"]) +
         "' differs), so its frames cannot be resumed; choose another --out, or --overwrite to render every frame "
         "again");
  return earlier;
}

// The frames_per_second an earlier render's record holds; 0 if there is none.
double earlier_rate(const YAML::Node& earlier) {
  const YAML::Node rate = earlier.IsMap() ? earlier["frames_per_second"] : YAML::Node();
  return rate && rate.IsScalar() ? std::max(0.0, rate.as<double>(0)) : 0;
}

void write_record(const std::string& dir, const YAML::Node& record) {
  AtomicFile file(join_path(dir, kRecordName));
  file.write("# c3reg rendergt: how this folder's ground truth was made. README's \"Ground truth\" section decodes "
             "each file.\n" +
             yaml_text(record));
  file.commit();
}

cv::Mat diffuse_u8(const cv::Mat& shading) {
  cv::Mat out;
  shading.convertTo(out, CV_8U, 255.0);  // saturating, rounded
  return out;
}

std::vector<cv::Mat> channels_of(const cv::Mat& image) {
  std::vector<cv::Mat> channels;
  cv::split(image, channels);
  return channels;
}

// Writes one frame's files; the render holds depth, normals and shading; flow is empty for frame 0.
void write_frame(const std::string& dir, int frame, const RenderResult& render, const cv::Mat& occlusion,
                 const cv::Mat& flow, bool exr) {
  auto path = [&](const char* suffix) { return join_path(dir, frame_file_name(frame, suffix)); };
  write_image(path("depth.tiff"), encode_depth_u16(render.depth_mm));
  write_image(path("normals.tiff"), encode_normals_u16(render.normals_camera));
  if (!flow.empty()) write_image(path("flow.tiff"), encode_flow_u16(flow));
  write_image(path("occlusion.png"), occlusion);
  write_image(path("diffuse.png"), diffuse_u8(render.shading));
  if (exr) {
    write_exr(path("depth.exr"), {{"Z", render.depth_mm}});
    const std::vector<cv::Mat> n = channels_of(render.normals_camera);
    write_exr(path("normals.exr"), {{"R", n[0]}, {"G", n[1]}, {"B", n[2]}});
    if (!flow.empty()) {
      const std::vector<cv::Mat> f = channels_of(flow);
      write_exr(path("flow.exr"), {{"R", f[0]}, {"G", f[1]}});
    }
  }
}

}  // namespace

std::string frame_file_name(int frame, const std::string& suffix) {
  char prefix[32];
  std::snprintf(prefix, sizeof prefix, "%04d_", frame);
  return prefix + suffix;
}

RenderGtReport run_rendergt(const RunConfig& run, const Registry& registry, const RenderGtOptions& options,
                            std::ostream& log) {
  const SequenceSettings& seq = run.sequence;
  const std::string out_dir = options.out_dir.empty() ? join_path(seq.dir, "rendergt") : options.out_dir;

  // Inputs, all checked before anything is written.
  Eigen::Isometry3d T_world_model;
  SequenceSettings cameras = seq;  // with a refined result: its hand-eye X and pose_start_time_s
  bool refined = false;
  std::string transform_source;
  if (options.transform_path.empty()) {
    T_world_model = transform_from_params(seq.initial_transform);
    transform_source = run.config.path() + " (sequence.initial_transform)";
  } else {
    std::string key;
    const YAML::Node file = load_yaml_file(options.transform_path, "file");
    T_world_model = transform_in_yaml(file, options.transform_path, {"final_transform", "ground_truth_transform"}, &key);
    transform_source = options.transform_path + " (" + key + ")";
    // A registration that refined the hand-eye X and the time offset found its transform for those, not for the
    // config's: the cameras must come from the same three.
    if (key == "final_transform" && read_refined_sequence(file, options.transform_path, &cameras.hand_eye, &cameras.pose_start_time_s)) {
      refined = true;
      transform_source += " with its refined hand-eye X and pose_start_time_s " + number_text(cameras.pose_start_time_s, 10) + " s";
    }
  }
  std::shared_ptr<const CameraModel> camera = registry.create<CameraModel>(run.camera.name, run.camera.params);
  auto renderer = registry.create<Renderer>(run.renderer.name, run.renderer.params);
  const int W = camera->width_px(), H = camera->height_px();
  const int num_frames = sequence_frame_count(seq);
  const PoseLog pose_log = seq.read_pose_log();
  std::vector<Eigen::Isometry3d> T_model_camera(num_frames);
  const Eigen::Isometry3d T_model_world = T_world_model.inverse();
  for (int f = 0; f < num_frames; ++f) {
    const double t = cameras.frame_time_s(f);
    if (!(t >= pose_log.first_time_s() && t <= pose_log.last_time_s()))
      fail(pose_log.path() + ": does not cover frame " + std::to_string(f) + " of " + std::to_string(num_frames) +
           " (t = " + number_text(t, 10) + " s): the log spans [" + number_text(pose_log.first_time_s(), 10) + ", " +
           number_text(pose_log.last_time_s(), 10) + "] s and the frames need [" + number_text(cameras.frame_time_s(0), 10) +
           ", " + number_text(cameras.frame_time_s(num_frames - 1), 10) + "] s (" +
           (refined ? "the result's refined pose_start_time_s" : "sequence.pose_start_time_s") +
           " + frame / frame_rate_hz); every frame needs a pose");
    T_model_camera[f] = T_model_world * camera_pose_from_robot(cameras.hand_eye, pose_log.at(t));
  }
  const cv::Mat mask = load_sequence_mask(seq, W, H);
  const YAML::Node resolved = resolved_config_yaml(run);
  YAML::Node settings = render_settings(run, resolved, T_world_model, num_frames, options);
  if (refined) {
    // A resume must not mix frames of two calibrations.
    settings["refined_hand_eye_X_row_major"] = flow_list(matrix_row_major(cameras.hand_eye.X));
    settings["refined_pose_start_time_s"] = cameras.pose_start_time_s;
  }
  std::vector<std::string> inputs = sequence_input_paths(run);
  inputs.push_back(options.transform_path);
  refuse_output_over_inputs(out_dir, inputs);
  const double earlier_frames_per_second = earlier_rate(check_output_folder(out_dir, settings, options.overwrite));
  // Which frames are already written (none in a folder that does not exist yet); read only, as a dry run may.
  std::vector<char> done(num_frames, 0);
  int to_render = 0;
  for (int f = 0; f < num_frames; ++f) {
    done[f] = !options.overwrite && frame_complete(out_dir, f, options.exr);
    to_render += !done[f];
  }
  if (options.dry_run) {
    log << resolved_config_text(run, resolved) << "dry run: would render " << to_render << " of " << num_frames << " frames (" << W << "x" << H
        << (options.exr ? ", with EXR" : "") << ") into " << out_dir << ", transform from " << transform_source
        << "\nnothing was rendered or written\n";
    RenderGtReport report;
    report.frames_total = num_frames;
    return report;
  }
  Mesh mesh = load_obj(seq.mesh_path);
  renderer->set_mesh(mesh);
  const RayTable rays = make_ray_table(*camera, mask);

  YAML::Node record;
  record["status"] = "incomplete";
  record["settings"] = settings;
  record["c3reg_version"] = C3REG_VERSION;
  record["git_commit"] = C3REG_GIT_COMMIT;
  record["date_utc"] = utc_timestamp();
  record["machine"] = machine_summary();
  record["config_file"] = run.config.path();
  record["transform_source"] = transform_source;
  record["T_world_model"] = transform_yaml(T_world_model);
  record["pose_file"] = "pose.txt: T_model_camera per frame (camera to the mesh's frame), column-major";
  record["coverage_max_depth_mm"] = options.coverage_max_depth_mm;
  record["config"] = resolved;
  make_dirs(out_dir);
  remove_stale_temporaries(out_dir);  // frames a killed run was writing
  write_output_marker(out_dir);
  write_record(out_dir, record);  // first: a read-only or missing disk fails here, before any rendering
  write_c3vd_pose_file(join_path(out_dir, "pose.txt"), T_model_camera);

  const int threads = run.threads > 0 ? run.threads : omp_get_max_threads();
  log << "rendergt: " << num_frames << " frames (" << to_render << " to render, " << num_frames - to_render
      << " already written), " << W << "x" << H << ", " << mesh.triangle_count() << " triangles, " << threads
      << " threads, transform from " << transform_source << "\n";

  // Frames are rendered in batches, parallel over frames (each render then runs on its own thread): phase A renders
  // (a frame already written only its depth and faces, for the coverage and its successor's flow), phase B computes
  // flow against the previous frame's depth and writes the files.
  const int batch = 4 * threads;  // frames per batch: enough that the wait for the slowest frame is rare
  CoverageMap coverage(mesh.faces.size(), options.coverage_max_depth_mm);
  // Buffers are reused from batch to batch: fresh 50 MB frames would cost a page fault per 4 kB.
  std::vector<RenderResult> renders(batch);
  std::vector<cv::Mat> occlusion(batch);
  cv::Mat previous_depth;  // of the last frame of the previous batch
  Progress progress(log, to_render, "frames", options.progress_terminal);
  std::mutex progress_mutex;
  for (int b0 = 0; b0 < num_frames; b0 += batch) {
    const int n = std::min(batch, num_frames - b0);
    parallel_for(n, threads, [&](int j) {
      const int f = b0 + j;
      const unsigned outputs = kRenderDepth | kRenderPrimitive | (done[f] ? 0u : kRenderNormals | kRenderShading);
      renderer->render(rays, T_model_camera[f], outputs, &renders[j]);
      if (!done[f]) renderer->render_occlusion(rays, T_model_camera[f], options.occlusion_range_mm, &occlusion[j]);
    });
    for (int j = 0; j < n; ++j) coverage.add_frame(renders[j].primitive_id, renders[j].depth_mm);
    parallel_for(n, threads, [&](int j) {
      const int f = b0 + j;
      if (done[f]) return;
      cv::Mat flow;
      if (f > 0) {
        const cv::Mat& depth_previous = j > 0 ? renders[j - 1].depth_mm : previous_depth;
        flow = optical_flow_to_previous(*camera, rays, renders[j].depth_mm,
                                        T_model_camera[f - 1].inverse() * T_model_camera[f], depth_previous);
      }
      write_frame(out_dir, f, renders[j], occlusion[j], flow, options.exr);
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        progress.advance();
      }
    });
    renders[n - 1].depth_mm.copyTo(previous_depth);
  }
  if (options.progress) progress.finish();

  RenderGtReport report;
  report.frames_total = num_frames;
  report.frames_rendered = to_render;
  report.frames_kept = num_frames - to_render;
  report.render_seconds = progress.elapsed_s();
  // Counted here, not by the progress line (which counts only when it is shown). A resume that found every frame
  // written renders none, and keeps the rate of the run that rendered them.
  report.frames_per_second = to_render > 0 && report.render_seconds > 0 ? to_render / report.render_seconds
                                                                        : earlier_frames_per_second;
  write_coverage(mesh, coverage.observed(), out_dir,
                 "c3reg coverage of " + std::to_string(num_frames) + " frames (faces seen at 0 < z-depth <= " +
                     number_text(options.coverage_max_depth_mm) + " mm)");
  report.coverage = summarize_coverage(mesh, coverage.observed());

  record["status"] = "complete";
  record["frames_rendered_this_run"] = report.frames_rendered;
  record["frames_kept_from_earlier_runs"] = report.frames_kept;
  record["render_seconds"] = report.render_seconds;
  if (report.frames_per_second > 0) record["frames_per_second"] = report.frames_per_second;
  record["threads"] = threads;
  record["observed_fraction_area"] = report.coverage.observed_fraction_area();
  write_record(out_dir, record);
  log << "wrote " << out_dir << ": " << num_frames << " frames, coverage " << number_text(100 * report.coverage.observed_fraction_area(), 4)
      << " % of the surface\n";
  return report;
}

}  // namespace c3reg::gt
