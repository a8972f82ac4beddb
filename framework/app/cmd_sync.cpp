// `c3reg sync CONFIG`: finds sequence.pose_start_time_s, the pose-log time of video frame 0, by correlating the
// video's optical flow with the camera's displacement; writes it into the config and plots both signals.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <opencv2/core.hpp>

#include "c3reg/atomic_file.h"
#include "c3reg/camera_model.h"
#include "c3reg/chart.h"
#include "c3reg/error.h"
#include "c3reg/frame_source.h"
#include "c3reg/image_io.h"
#include "c3reg/recording/sequence_config.h"
#include "c3reg/recording/sync.h"
#include "c3reg/run_config.h"
#include "commands.h"
#include "common_flags.h"
#include "result_fields.h"

namespace c3reg_app {
namespace {

// Zero mean, unit variance, so flow (px) and displacement (mm) share one axis.
std::vector<double> standardized(const std::vector<double>& v) {
  double mean = 0, var = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (double x : v) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / static_cast<double>(v.size()));
  std::vector<double> out;
  for (double x : v) out.push_back(sd > 0 ? (x - mean) / sd : 0.0);
  return out;
}

// Top: both signals at the best offset against frame index; bottom: the correlation against the offset.
cv::Mat sync_plot(const c3reg::SyncResult& r, bool detrended) {
  const auto shown = [detrended](const std::vector<double>& v) {
    return standardized(detrended ? c3reg::linear_detrended(v) : v);
  };
  c3reg::chart::LineChart signals;
  signals.title = "Motion per frame at pose_start_time_s = " + c3reg::number_text(r.time_offset_s, 9) + " s (r = " +
                  c3reg::number_text(r.peak_correlation, 3) + ")";
  signals.x_label = "frame pair (f, f+1)";
  signals.y_label = detrended ? "detrended, standardized" : "standardized";
  for (std::size_t f = 0; f < r.flow_px.size(); ++f) signals.x.push_back(static_cast<double>(f));
  signals.series.push_back({"optical flow (px/frame)", shown(r.flow_px), {}, {}});
  signals.series.push_back({"camera displacement (mm/frame)", shown(r.displacement_mm), {}, {}});

  // At most ~240 points, so the markers stay apart; the grid is finer than a chart can show anyway.
  c3reg::chart::LineChart curve;
  curve.title = "Correlation of flow and displacement against the offset";
  curve.x_label = "pose-log time of frame 0 (s)";
  curve.y_label = "Pearson r";
  c3reg::chart::Series r_series{"", {}, {}, {}};
  const std::size_t n = r.curve_offset_s.size(), stride = std::max<std::size_t>(1, (n + 239) / 240);
  for (std::size_t i = 0; i < n; i += stride) {
    curve.x.push_back(r.curve_offset_s[i]);
    r_series.y.push_back(r.curve_correlation[i]);
  }
  curve.series.push_back(r_series);

  cv::Mat top = c3reg::chart::draw(signals, 960, 480), bottom, both;
  if (curve.x.size() >= 2) {
    bottom = c3reg::chart::draw(curve, 960, 400);
    cv::vconcat(top, bottom, both);
    return both;
  }
  return top;
}

}  // namespace

void add_sync_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand(
      "sync", "Find the video / pose-log time offset (sequence.pose_start_time_s) from optical flow and pose motion");
  struct Args {
    std::string config, plot;
    ConfigFlags flags;
    bool no_write = false, json = false;
    double around_s = std::nan(""), window_s = std::nan("");
    c3reg::SyncOptions options;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("config", args->config, "Sequence config (YAML, or a C3VD folder / its config.ini)")->required();
  add_config_flags(cmd, &args->flags, "sequence.num_frames=300", false, false);
  cmd->add_option("--plot", args->plot,
                  "PNG of both signals and the correlation curve (default: <config folder>/sync.png, none with "
                  "--no-write)");
  cmd->add_flag("--no-write", args->no_write,
                "Print the offset only: write no file (neither the config nor, unless --plot names it, the plot)");
  add_json_flag(cmd, &args->json);
  cmd->add_option("--flow-width", args->options.flow_width_px, "Width of the images optical flow runs on (px)")
      ->capture_default_str()->check(CLI::Range(16, 4096));
  cmd->add_option("--mask-erosion", args->options.mask_erosion_px, "Scope mask erosion at the flow width (px)")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  cmd->add_option("--rotation-length", args->options.rotation_length_mm_per_rad,
                  "Displacement counted per radian of rotation (mm/rad; about the viewing distance)")
      ->capture_default_str()->check(CLI::Range(0.0, 1e4));
  cmd->add_option("--grid-step", args->options.grid_step_frames, "Coarse search step (frame periods), refined after")
      ->capture_default_str()->check(CLI::Range(1e-3, 1.0));
  auto* no_detrend = cmd->add_flag("--no-detrend", "Correlate the signals as they are, without removing their linear trends");
  cmd->add_option("--min", args->options.min_offset_s, "Smallest frame-0 pose-log time to search (s)");
  cmd->add_option("--max", args->options.max_offset_s, "Largest frame-0 pose-log time to search (s)");
  auto* around = cmd->add_option("--around", args->around_s, "Centre of the search window (s; default: the config's pose_start_time_s)");
  auto* window = cmd->add_option("--window", args->window_s, "Search only within ± this of --around (s)")->check(CLI::PositiveNumber);
  around->needs(window);
  window->excludes("--min")->excludes("--max");
  cmd->callback([action, args, no_detrend]() {
    *action = [args, no_detrend]() {
      const auto t0 = std::chrono::steady_clock::now();
      c3reg::Config config = c3reg::load_sequence_config(args->config, args->flags.all_sets());
      c3reg::Registry& registry = loaded_registry(plugin_folders(config, args->flags));
      const c3reg::RunConfig run = c3reg::resolve_run_config(config, registry);
      c3reg::SyncOptions options = args->options;
      options.detrend = no_detrend->count() == 0;
      if (!std::isnan(args->window_s)) {
        const double centre = std::isnan(args->around_s) ? run.sequence.pose_start_time_s : args->around_s;
        options.min_offset_s = centre - args->window_s;
        options.max_offset_s = centre + args->window_s;
      }
      // --no-write writes nothing it was not asked for by name: the default plot beside the config is a write too.
      const std::string plot_path = !args->plot.empty() ? args->plot
                                    : args->no_write    ? std::string()
                                                        : c3reg::join_path(config.dir(), "sync.png");

      {
        // Flow needs no intrinsics, but frames of another size than the camera's are a broken recording: say so
        // here, naming the config line, rather than let the mask check blame the mask.
        const auto camera = registry.create<c3reg::CameraModel>(run.camera.name, run.camera.params);
        c3reg::open_frame_source(run.sequence, camera->width_px(), camera->height_px())->read(0);
      }
      const c3reg::SyncResult r = c3reg::synchronize_sequence(run.sequence, options);
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double change_s = r.time_offset_s - run.sequence.pose_start_time_s;
      std::vector<std::string> warnings;
      if (r.peak_at_range_edge)
        warnings.push_back("the peak is at the end of the searched range; the true offset may lie outside it");
      const bool low_peak = r.peak_correlation < 0.5;
      if (low_peak)
        warnings.push_back("the peak correlation is low; check the plot before trusting the offset");
      // With --json, stdout holds the one object; what a person reads goes to stderr.
      std::ostream& notes = args->json ? std::cerr : std::cout;
      if (!args->json) {
        std::printf("c3reg sync: %d frames, optical flow at %dx%d px, %zu offsets in [%.6f, %.6f] s\n", r.frames_used,
                    r.flow_width_px, r.flow_height_px, r.curve_offset_s.size(), r.searched_min_s, r.searched_max_s);
        std::printf("time_offset_s: %.9f\n", r.time_offset_s);
        std::printf("peak_correlation: %.6f\n", r.peak_correlation);
        std::printf("was: %.9f s (change %+.6f s = %+.3f frames)\n", run.sequence.pose_start_time_s, change_s,
                    change_s * run.sequence.frame_rate_hz);
      }
      for (const auto& w : warnings) notes << "warning: " << w << "\n";

      if (!plot_path.empty()) {
        c3reg::write_image(plot_path, sync_plot(r, options.detrend));
        notes << "wrote " << plot_path << "\n";
      }
      if (!args->no_write) {
        c3reg::update_sequence_config(config, c3reg::SequenceValue::PoseStartTime, {r.time_offset_s});
        notes << "wrote " << config.path() << " (sequence.pose_start_time_s)\n";
      }
      notes << std::flush;
      if (args->json) {
        ResultFields out;
        out.number("time_offset_s", r.time_offset_s, 9);
        out.number("peak_correlation", r.peak_correlation, 6);
        out.number("previous_time_offset_s", run.sequence.pose_start_time_s, 9);
        out.number("change_s", change_s, 6);
        out.number("change_frames", change_s * run.sequence.frame_rate_hz, 3);
        out.count("frames_used", r.frames_used);
        out.count("flow_width_px", r.flow_width_px);
        out.count("flow_height_px", r.flow_height_px);
        out.count("offsets_searched", static_cast<long>(r.curve_offset_s.size()));
        out.number("searched_min_s", r.searched_min_s, 6);
        out.number("searched_max_s", r.searched_max_s, 6);
        out.flag("peak_at_range_edge", r.peak_at_range_edge);
        out.flag("low_peak_correlation", low_peak);
        out.text("plot", plot_path);
        out.text("config_written", args->no_write ? "" : config.path());
        out.number("time_s", seconds, 2);
        out.print(stdout, true);
      } else {
        std::printf("time: %.2f s\n", seconds);
      }
      return 0;
    };
  });
}

}  // namespace c3reg_app
