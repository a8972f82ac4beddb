#include "c3reg/depth_frames.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "c3reg/atomic_file.h"
#include "c3reg/c3vd_codec.h"
#include "c3reg/camera_model.h"
#include "c3reg/config.h"
#include "c3reg/depth_estimator.h"
#include "c3reg/error.h"
#include "c3reg/frame_source.h"
#include "c3reg/gt/rendergt.h"
#include "c3reg/image_io.h"
#include "c3reg/machine.h"
#include "c3reg/output_folder.h"
#include "c3reg/registration_inputs.h"
#include "c3reg/sequence_inputs.h"
#include "c3reg/version.h"

namespace c3reg {

DepthFramesReport write_estimated_depth(const RunConfig& run, const Registry& registry, const DepthFramesOptions& options,
                                        std::ostream& log) {
  if (options.out_dir.empty()) fail("depth: no output folder given");
  refuse_output_over_inputs(options.out_dir, sequence_input_paths(run));
  auto camera = registry.create<CameraModel>(run.camera.name, run.camera.params);
  auto estimator = registry.create<DepthEstimator>(run.depth_estimator.name, run.depth_estimator.params);
  const int W = camera->width_px(), H = camera->height_px();
  auto frames = open_frame_source(run.sequence, W, H);
  const int count = frames->frame_count();
  const int first = options.first_frame, last = options.last_frame < 0 ? count - 1 : options.last_frame;
  if (first < 0 || first > last || last >= count)
    fail(run.config.path() + ": frames " + std::to_string(first) + " to " + std::to_string(last) +
         " asked, but the sequence has frames 0 to " + std::to_string(count - 1));
  const cv::Mat mask = load_sequence_mask(run.sequence, W, H);

  StagedDir staged(options.out_dir, options.overwrite);
  log << "depth: frames " << first << " to " << last << " of " << sequence_frames_path(run.sequence) << ", " << W << "x" << H
      << ", estimator " << run.depth_estimator.name << "\n";
  DepthFramesReport report;
  double total_ms = 0;
  for (int f = first; f <= last; ++f) {
    const KeyframeInput input = keyframe_input(run.sequence, *camera, *frames, mask, f);
    const auto start = std::chrono::steady_clock::now();
    const cv::Mat depth_mm = estimate_target_depth(*estimator, run.depth_estimator.name, input);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    total_ms += ms;
    report.max_ms = std::max(report.max_ms, ms);
    write_image(join_path(staged.path(), gt::frame_file_name(f, "depth.tiff")), encode_depth_u16(depth_mm));
    ++report.frames;
    if (report.frames % 20 == 0 || f == last)
      log << "  frame " << f << " (" << report.frames << "/" << last - first + 1 << ")\n" << std::flush;
  }
  report.mean_ms = total_ms / report.frames;

  YAML::Node record;
  record["estimator"] = run.depth_estimator.name;
  record["first_frame"] = first;
  record["last_frame"] = last;
  record["frames"] = report.frames;
  record["encoding"] = "NNNN_depth.tiff: uint16, depth (mm) = code / 65535 x 100; 0 outside the mask or without depth";
  record["mean_ms_per_frame"] = report.mean_ms;
  record["max_ms_per_frame"] = report.max_ms;
  // What a later registration puts in its config to use these frames instead of running the estimator again.
  YAML::Node reuse;
  reuse["plugin"] = "files";
  reuse["folder"] = std::filesystem::absolute(options.out_dir).lexically_normal().string();
  reuse["pattern"] = "%04d_depth.tiff";
  record["read_back_with"] = reuse;
  record["c3reg_version"] = C3REG_VERSION;
  record["git_commit"] = C3REG_GIT_COMMIT;
  record["date_utc"] = utc_timestamp();
  record["machine"] = machine_summary();
  record["config_file"] = run.config.path();
  record["config"] = resolved_config_yaml(run);
  write_file_atomically(join_path(staged.path(), "depth.yaml"), yaml_text(record));
  staged.commit();
  log << "wrote " << staged.final_path() << ": " << report.frames << " depth frames, " << number_text(report.mean_ms, 3)
      << " ms per frame on average (" << number_text(report.max_ms, 3) << " at most)\n";
  return report;
}

}  // namespace c3reg
