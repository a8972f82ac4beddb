// `c3reg export`'s job (see training_export.h): undistort the frames, depth and mask of a rendergt folder to a
// pinhole camera, sample the observed surface from the depth, and hand both to a format's writer.
#include "c3reg/export/training_export.h"

#include <omp.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "c3reg/atomic_file.h"
#include "c3reg/c3vd_codec.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/file_hash.h"
#include "c3reg/frame_source.h"
#include "c3reg/gt/pose_file.h"
#include "c3reg/gt/rendergt.h"
#include "c3reg/image_io.h"
#include "c3reg/machine.h"
#include "c3reg/output_folder.h"
#include "c3reg/parallel_for.h"
#include "c3reg/recording/undistort.h"
#include "c3reg/plugin.h"
#include "c3reg/sequence_inputs.h"
#include "c3reg/version.h"
#include "exported_scene.h"

namespace c3reg {

using export_detail::ExportedFrame;
using export_detail::ExportedScene;
using export_detail::SurfacePoint;

std::string export_frame_name(int frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%04d.png", frame);
  return name;
}

namespace {

// The rendergt folder's record, read once: refused when it is not one, or when its render did not finish.
YAML::Node load_complete_rendergt_record(const std::string& gt_dir, std::string* record_path) {
  if (!std::filesystem::is_directory(gt_dir)) fail(gt_dir + ": no such folder (expected a `c3reg rendergt` output)");
  *record_path = join_path(gt_dir, "rendergt.yaml");
  const YAML::Node node = load_yaml_file(*record_path, "file (expected a `c3reg rendergt` output folder)");
  const std::string status = node.IsMap() && node["status"] ? node["status"].as<std::string>("") : "";
  if (status != "complete")
    fail(*record_path + ": status is '" + status + "', expected 'complete': finish the render (run rendergt again) first");
  return node;
}

// The frames must be resampled with the camera and mask the depth was rendered with: a config that says otherwise
// (another sequence, a --set of the camera) would pair each frame's depth with a wrongly resampled image.
void check_same_camera_and_mask(const YAML::Node& record, const std::string& record_path, const RunConfig& run) {
  const YAML::Node settings = record["settings"];
  const YAML::Node rendered = settings ? settings["camera"] : YAML::Node();
  const YAML::Node camera = resolved_config_yaml(run)["camera"];
  if (!rendered || !rendered.IsMap()) fail(record_path + ": no settings.camera (expected what c3reg rendergt writes)");
  auto shown = [](const YAML::Node& n) { return n.IsScalar() ? n.Scalar() : yaml_text(n); };
  for (const auto& kv : rendered) {
    const std::string key = kv.first.as<std::string>();
    if (!camera[key] || yaml_text(camera[key]) != yaml_text(kv.second))
      fail(record_path + ": the ground truth was rendered with camera." + key + " = " + shown(kv.second) + ", but " +
           run.config.path() + " gives " + (camera[key] ? shown(camera[key]) : std::string("none")) +
           ": pass the config it was rendered from (--config)");
  }
  const YAML::Node mask = settings["inputs"] ? settings["inputs"]["mask"] : YAML::Node();
  const std::string now = run.sequence.mask_path.empty() ? "" : file_content_hash(run.sequence.mask_path);
  if ((mask ? mask.as<std::string>("") : std::string()) != now)
    fail(record_path + ": the ground truth was rendered with another scope mask than " + run.config.path() +
         " gives (" + (run.sequence.mask_path.empty() ? std::string("none") : run.sequence.mask_path) +
         "): pass the config it was rendered from (--config)");
}

// Points on a grid of `stride` pixels, shifted from frame to frame so that the frames do not all sample the same
// rays; only where the pinhole pixel is valid and the depth holds a surface short of C3VD's full scale (a clipped
// depth is not a surface point).
std::vector<SurfacePoint> sample_surface(const cv::Mat& depth_mm, const cv::Mat& bgr, const cv::Mat& valid,
                                         const PinholeIntrinsics& k, const Eigen::Isometry3d& T_world_camera,
                                         int stride, int frame) {
  std::vector<SurfacePoint> out;
  if (stride <= 0) return out;
  const int du = (frame * 7) % stride, dv = (frame * 3) % stride;
  for (int v = dv; v < depth_mm.rows; v += stride)
    for (int u = du; u < depth_mm.cols; u += stride) {
      const float z = depth_mm.at<float>(v, u);
      if (!valid.at<uint8_t>(v, u) || !(z > 0) || !(z < kC3vdDepthFullScaleMm)) continue;
      SurfacePoint s;
      s.pixel = Eigen::Vector2d(u, v);
      s.X_world_mm = T_world_camera * Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      const cv::Vec3b c = bgr.at<cv::Vec3b>(v, u);
      s.rgb = {c[2], c[1], c[0]};
      out.push_back(s);
    }
  return out;
}

}  // namespace

TrainingExportReport run_training_export(const RunConfig& run, const Registry& registry,
                                         const TrainingExportOptions& options, std::ostream& log) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool colmap = options.format == ExportFormat::Colmap;
  const char* format = colmap ? "colmap" : "nerfstudio";
  const PinholeIntrinsics pinhole = PinholeIntrinsics::from_horizontal_fov(options.fov_deg, options.width_px, options.height_px);
  if (options.out_dir.empty()) fail("export: no output folder given");
  if (options.max_points < 0) fail("--points " + std::to_string(options.max_points) + ": expected 0 or more");
  std::string record_path;
  const YAML::Node rendergt_record = load_complete_rendergt_record(options.gt_dir, &record_path);
  const std::string pose_path = join_path(options.gt_dir, "pose.txt");
  const std::vector<Eigen::Isometry3d> T_world_camera = gt::read_c3vd_pose_file(pose_path);
  const int n = static_cast<int>(T_world_camera.size());

  const SequenceSettings& seq = run.sequence;
  check_same_camera_and_mask(rendergt_record, record_path, run);
  std::shared_ptr<const CameraModel> omni = registry.create<CameraModel>(run.camera.name, run.camera.params);
  const int W = omni->width_px(), H = omni->height_px();
  const cv::Mat source_mask = load_sequence_mask(seq, W, H);
  const std::unique_ptr<FrameSource> frames = open_frame_source(seq, W, H);
  if (frames->frame_count() < n)
    fail(pose_path + ": holds " + std::to_string(n) + " frames, but the sequence (" + run.config.path() + ") has " +
         std::to_string(frames->frame_count()) + ": pass the config the ground truth was rendered from (--config)");
  auto depth_path = [&](int f) { return join_path(options.gt_dir, gt::frame_file_name(f, "depth.tiff")); };
  for (int f = 0; f < n; ++f)
    if (!path_exists(depth_path(f))) fail(depth_path(f) + ": no such file (the rendergt folder lacks frame " + std::to_string(f) + ")");

  std::vector<std::string> inputs = sequence_input_paths(run);
  inputs.push_back(options.gt_dir);
  refuse_output_over_inputs(options.out_dir, inputs);
  StagedDir out(options.out_dir, options.overwrite);
  const UndistortMap map(omni, source_mask, pinhole);
  const int valid_px = cv::countNonZero(map.valid());
  if (valid_px == 0)
    fail("export: the omni camera sees none of the pinhole camera's pixels inside the mask (check --fov and the mask)");
  // A grid step that gives about max_points over every frame's valid pixels (fewer where there is no surface).
  const int stride = options.max_points == 0 ? 0
                     : std::max(1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n) * valid_px /
                                                                        static_cast<double>(options.max_points)))));
  log << "export " << format << ": " << n << " frames " << W << "x" << H << " (" << run.camera.name << ") -> pinhole "
      << pinhole.width_px << "x" << pinhole.height_px << ", horizontal fov " << number_text(options.fov_deg)
      << " deg, f = " << number_text(pinhole.fx, 8) << " px, "
      << number_text(100.0 * valid_px / static_cast<double>(map.valid().total()), 4) << " % of the pixels valid\n";

  const std::string images_dir = join_path(out.path(), "images"), depth_dir = join_path(out.path(), "depth");
  const std::string masks_dir = join_path(out.path(), "masks");
  for (const auto& d : {images_dir, depth_dir, masks_dir}) make_dirs(d);
  const std::string nerfstudio_mask = "masks/mask.png";
  if (!colmap) write_image(join_path(out.path(), nerfstudio_mask), map.valid());

  ExportedScene scene;
  scene.pinhole = pinhole;
  scene.frames.resize(static_cast<std::size_t>(n));
  const int threads = run.threads > 0 ? run.threads : omp_get_max_threads();
  parallel_for(n, threads, [&](int f) {
    ExportedFrame& e = scene.frames[static_cast<std::size_t>(f)];
    e.frame = f;
    e.name = export_frame_name(f);
    e.T_world_camera = T_world_camera[static_cast<std::size_t>(f)];
    const cv::Mat bgr = map.linear(frames->read(f));
    // C3VD's code 65535 means "100 mm or further", not a wall at 100 mm: a training tool that read it as depth would
    // learn one (nerfstudio's depth losses skip only 0). It becomes "no surface" before resampling, so that no
    // pinhole pixel blends it in.
    cv::Mat omni_depth = read_depth_frame(depth_path(f), W, H);
    omni_depth.setTo(0, omni_depth >= kC3vdDepthFullScaleMm);
    const cv::Mat depth = map.depth(omni_depth);
    write_image(join_path(images_dir, e.name), bgr);
    write_image(join_path(depth_dir, e.name), encode_depth_u16(depth));
    // COLMAP's --ImageReader.mask_path names a mask after its image: 0000.png -> 0000.png.png.
    if (colmap) write_image(join_path(masks_dir, e.name + ".png"), map.valid());
    e.points = sample_surface(depth, bgr, map.valid(), pinhole, e.T_world_camera, stride, f);
  });
  TrainingExportReport report;
  report.frames = n;
  for (const auto& e : scene.frames) report.points += static_cast<long>(e.points.size());

  // A depth code's size in metres, which nerfstudio's depth_unit_scale_factor must be given.
  const double depth_unit_m = kC3vdDepthFullScaleMm / 65535.0 / 1000.0;
  if (colmap)
    export_detail::write_colmap_model(join_path(out.path(), "sparse/0"), scene);
  else
    export_detail::write_nerfstudio(out.path(), scene, nerfstudio_mask, depth_unit_m);

  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  YAML::Node record;
  record["format"] = format;
  record["gt_folder"] = std::filesystem::absolute(options.gt_dir).lexically_normal().string();
  record["source_config"] = std::filesystem::absolute(run.config.path()).lexically_normal().string();
  record["source_camera"] = params_to_yaml(run.camera.params, run.camera.info->params);
  record["source_camera"]["plugin"] = run.camera.name;
  record["fov_deg"] = options.fov_deg;
  record["pinhole_c3reg"]["width_px"] = pinhole.width_px;
  record["pinhole_c3reg"]["height_px"] = pinhole.height_px;
  record["pinhole_c3reg"]["fx"] = pinhole.fx;
  record["pinhole_c3reg"]["fy"] = pinhole.fy;
  record["pinhole_c3reg"]["cx"] = pinhole.cx;
  record["pinhole_c3reg"]["cy"] = pinhole.cy;
  record["valid_fraction"] = static_cast<double>(valid_px) / static_cast<double>(map.valid().total());
  record["frames"] = n;
  record["points"] = report.points;
  record["point_grid_step_px"] = stride;
  record["conventions"] =
      colmap ? "world: the mesh's frame in mm (rendergt's pose.txt); images.txt: world-to-camera, camera x right, y down, "
               "z forward; pixel centres at +0.5 (COLMAP)"
             : "world: the mesh's frame in metres; transform_matrix: camera-to-world, camera x right, y up, z backward "
               "(OpenGL); pixel centres at +0.5";
  record["depth_encoding"] = "16-bit PNG, z-depth: code * " + number_text(depth_unit_m * 1000.0, 17) +
                             " mm (C3VD: 65535 = 100 mm), 0 = no surface";
  record["seconds"] = report.seconds;
  record["threads"] = threads;
  record["c3reg_version"] = C3REG_VERSION;
  record["git_commit"] = C3REG_GIT_COMMIT;
  record["date_utc"] = utc_timestamp();
  record["machine"] = machine_summary();
  write_file_atomically(join_path(out.path(), "export.yaml"),
                        "# c3reg export: how this folder was made (docs/exports.md).\n" + yaml_text(record));
  out.commit();
  log << "wrote " << out.final_path() << ": " << n << " frames, " << report.points << " surface points in "
      << number_text(report.seconds, 3) << " s\n";
  return report;
}

}  // namespace c3reg
