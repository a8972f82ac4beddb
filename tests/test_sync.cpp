// Video / pose-log synchronization (`c3reg sync`): known offsets recovered from synthetic stop-and-go sequences
// (synth sequence --time-offset S writes pose_start_time_s = 1, so the truth is 1 + S), the offset search on a
// closed-form signal, bad input refused by name, and the command's output.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>

#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/plugin.h"
#include "c3reg/pose_log.h"
#include "c3reg/recording/sync.h"
#include "c3reg/run_config.h"
#include "c3reg/synth/trajectory.h"
#include "test_fixture_sequence.h"
#include "test_helpers.h"

namespace {

constexpr double kFps = 30, kFramePeriod = 1 / kFps;

// 90 frames (3 s) with the speed going from 0 to 10 mm/s and back; small images, since flow needs no detail.
std::string sync_sequence(const std::string& name, const std::string& trajectory, int seed, double time_offset_s) {
  char offset[32];
  std::snprintf(offset, sizeof offset, "%.17g", time_offset_s);
  return c3reg_test::fixture_synth_sequence(name, "--trajectory " + trajectory +
                                                      " --stop-go 1.5 --speed 5 --frames 90 --scale 0.1 --seed " +
                                                      std::to_string(seed) + " --time-offset " + offset);
}

// Sequence A: a positive offset of 7.11 frames; B: a negative one of -12.369 frames, on another trajectory.
const double kOffsetA = 0.237, kOffsetB = -0.4123;
std::string sequence_a() { return sync_sequence("sync_complex", "complex", 3, kOffsetA); }
std::string sequence_b() { return sync_sequence("sync_moderate", "moderate", 12, kOffsetB); }

c3reg::RunConfig run_of(const std::string& seq) {
  return c3reg::resolve_run_config(c3reg::Config::load(seq + "/config.yaml", {}), c3reg_test::test_registry());
}

c3reg::SyncOptions small_options() {
  c3reg::SyncOptions o;
  o.flow_width_px = 120;
  return o;
}

using c3reg_test::error_of;

// The first `lines` samples of a log, as another log file.
std::string truncated_log(const std::string& from, const std::string& to, int lines) {
  const c3reg::PoseLog log(from);
  std::vector<double> t(log.times_s().begin(), log.times_s().begin() + lines);
  std::vector<Eigen::Isometry3d> p(log.poses().begin(), log.poses().begin() + lines);
  c3reg::write_pose_log(to, t, p);
  return to;
}

}  // namespace

TEST_CASE("sync: recovers a known offset within a fraction of a frame, at the correlation's peak", "[sync]") {
  const std::string seq = sequence_a();
  const c3reg::RunConfig run = run_of(seq);
  REQUIRE(run.sequence.pose_start_time_s == 1.0);  // what synth writes; the truth is 1 + the shift
  const c3reg::SyncResult r = c3reg::synchronize_sequence(run.sequence, small_options());
  const double truth = 1.0 + kOffsetA, error = r.time_offset_s - truth;
  std::printf("sync A: truth %.6f s, found %.6f s, error %+.4f s = %+.3f frames, r = %.4f\n", truth, r.time_offset_s,
              error, error / kFramePeriod, r.peak_correlation);
  CHECK(std::abs(error) < kFramePeriod);  // the requirement
  CHECK(std::abs(error) < 0.5 * kFramePeriod);
  CHECK(r.peak_correlation > 0.8);
  CHECK(!r.peak_at_range_edge);

  // The searched range is where the log covers all 90 frames.
  const c3reg::PoseLog log(run.sequence.pose_log_path);
  CHECK(r.frames_used == 90);
  CHECK(r.searched_min_s == Approx(log.first_time_s()).margin(1e-6));
  CHECK(r.searched_max_s == Approx(log.last_time_s() - 89 / kFps).margin(1e-6));
  CHECK(r.flow_width_px == 120);
  CHECK(r.flow_height_px == 96);  // 135x108 at 120 px wide

  // The correlation curve's maximum is the grid point next to the answer, and the refined peak beats it.
  REQUIRE(r.curve_offset_s.size() == r.curve_correlation.size());
  REQUIRE(r.curve_offset_s.size() > 100);
  std::size_t best = 0;
  for (std::size_t i = 0; i < r.curve_correlation.size(); ++i)
    if (r.curve_correlation[i] > r.curve_correlation[best]) best = i;
  CHECK(std::abs(r.curve_offset_s[best] - r.time_offset_s) <= 0.1 * kFramePeriod + 1e-9);
  CHECK(r.peak_correlation >= r.curve_correlation[best]);
  // Far from the answer the signals do not match.
  CHECK(r.curve_correlation.front() < r.peak_correlation - 0.3);
  CHECK(r.curve_correlation.back() < r.peak_correlation - 0.3);

  // The returned signals are the ones correlated.
  CHECK(r.flow_px.size() == 89);
  const std::vector<double> d = c3reg::pose_displacement_signal(log, run.sequence.hand_eye, r.time_offset_s, kFps, 89, 25);
  REQUIRE(r.displacement_mm.size() == d.size());
  for (std::size_t i = 0; i < d.size(); ++i) CHECK(r.displacement_mm[i] == d[i]);
  CHECK(c3reg::pearson_correlation(c3reg::linear_detrended(r.flow_px), c3reg::linear_detrended(d)) ==
        Approx(r.peak_correlation).epsilon(1e-12));
}

TEST_CASE("sync: a negative, non-integer-frame offset on another trajectory, and a window around it", "[sync]") {
  const std::string seq = sequence_b();
  const c3reg::RunConfig run = run_of(seq);
  c3reg::SyncOptions options = small_options();
  const c3reg::SyncResult r = c3reg::synchronize_sequence(run.sequence, options);
  const double truth = 1.0 + kOffsetB, error = r.time_offset_s - truth;
  std::printf("sync B: truth %.6f s, found %.6f s, error %+.4f s = %+.3f frames, r = %.4f\n", truth, r.time_offset_s,
              error, error / kFramePeriod, r.peak_correlation);
  CHECK(std::abs(error) < kFramePeriod);
  CHECK(r.peak_correlation > 0.9);

  // A window around the answer finds the same peak from a shorter curve.
  options.min_offset_s = truth - 0.2;
  options.max_offset_s = truth + 0.2;
  const c3reg::SyncResult windowed = c3reg::synchronize_sequence(run.sequence, options);
  CHECK(windowed.time_offset_s == Approx(r.time_offset_s).margin(1e-6));
  CHECK(windowed.searched_min_s == Approx(truth - 0.2));
  CHECK(windowed.curve_offset_s.size() == 121);  // 0.4 s in steps of a tenth of a frame, both ends
  // A window that misses the answer says so by its edge.
  options.min_offset_s = truth + 0.15;
  options.max_offset_s = truth + 0.3;
  const c3reg::SyncResult beside = c3reg::synchronize_sequence(run.sequence, options);
  CHECK(beside.peak_at_range_edge);
  CHECK(beside.time_offset_s == Approx(truth + 0.15).margin(1e-6));
}

TEST_CASE("sync: the search finds the offset of a signal made from the log itself", "[sync]") {
  // A video signal that is exactly an affine function of the displacement at a known offset: the peak must be
  // that offset (r = 1) up to the golden-section tolerance, for each grid step.
  const std::string seq = sequence_a();
  const c3reg::RunConfig run = run_of(seq);
  const c3reg::PoseLog log(run.sequence.pose_log_path);
  const double known = 0.9876543;
  std::vector<double> flow = c3reg::pose_displacement_signal(log, run.sequence.hand_eye, known, kFps, 60, 25);
  for (double& f : flow) f = 3 * f + 0.5;
  for (double step : {0.1, 0.5, 1.0}) {
    c3reg::SyncOptions options;
    options.grid_step_frames = step;
    for (bool detrend : {true, false}) {
      options.detrend = detrend;
      const c3reg::SyncResult r = c3reg::find_time_offset(flow, log, run.sequence.hand_eye, kFps, options);
      CHECK(r.time_offset_s == Approx(known).margin(1e-5));
      CHECK(r.peak_correlation == Approx(1).margin(1e-9));
    }
  }
  // Pearson and the detrending, on closed forms.
  CHECK(c3reg::pearson_correlation({1, 2, 3, 4}, {2, 4, 6, 8}) == Approx(1));
  CHECK(c3reg::pearson_correlation({1, 2, 3, 4}, {8, 6, 4, 2}) == Approx(-1));
  CHECK(std::isnan(c3reg::pearson_correlation({1, 2, 3}, {5, 5, 5})));
  const std::vector<double> line_plus_bump = c3reg::linear_detrended({1, 3, 9, 7, 9});  // 2i + 1, bump +4 at i = 2
  const std::vector<double> expected = {-0.8, -0.8, 3.2, -0.8, -0.8};
  for (std::size_t i = 0; i < expected.size(); ++i) CHECK(line_plus_bump[i] == Approx(expected[i]));
}

TEST_CASE("sync: bad input is refused with the file and the reason", "[sync][bad_input]") {
  const std::string seq = sequence_a();
  c3reg::RunConfig run = run_of(seq);
  c3reg_test::TempDir dir("sync_bad");
  const c3reg::PoseLog log(run.sequence.pose_log_path);

  SECTION("a pose log shorter than the video") {
    run.sequence.pose_log_path = truncated_log(seq + "/pose.txt", dir / "short.txt", 100);  // 1.6 s for 3 s of video
    const std::string e = error_of([&] { c3reg::synchronize_sequence(run.sequence, small_options()); });
    CHECK(e.rfind(dir / "short.txt" + ": the pose log spans [", 0) == 0);
    CHECK(e.find("shorter than the video's 90 frames at 30 Hz (2.96667 s): it covers the video at no offset") !=
          std::string::npos);
  }
  SECTION("a search window where the log does not cover the video") {
    c3reg::SyncOptions options = small_options();
    options.min_offset_s = 50, options.max_offset_s = 60;
    const std::string e = error_of([&] { c3reg::synchronize_sequence(run.sequence, options); });
    CHECK(e.rfind(run.sequence.pose_log_path + ": the pose log covers the video for frame-0 times in [", 0) == 0);
    CHECK(e.find("none of them inside the search window [50, 60] s") != std::string::npos);
  }
  SECTION("a still camera") {
    std::vector<Eigen::Isometry3d> still(log.times_s().size(), log.poses().front());
    c3reg::write_pose_log(dir / "still.txt", log.times_s(), still);
    const c3reg::PoseLog still_log(dir / "still.txt");
    const std::vector<double> flow = {1, 2, 1, 2, 3, 2, 1, 2, 3, 1};
    const std::string e = error_of([&] { c3reg::find_time_offset(flow, still_log, run.sequence.hand_eye, kFps, {}); });
    CHECK(e.rfind(dir / "still.txt" + ": the camera's displacement per frame is constant (or changes only linearly)", 0) == 0);
  }
  SECTION("a video without motion, or too short") {
    const std::vector<double> zero(40, 0.0), constant(40, 1.5);
    CHECK(error_of([&] { c3reg::find_time_offset(zero, log, run.sequence.hand_eye, kFps, {}); })
              .rfind("sync: the video shows no motion (mean optical flow 0 px/frame over 40 frame pairs)", 0) == 0);
    CHECK(error_of([&] { c3reg::find_time_offset(constant, log, run.sequence.hand_eye, kFps, {}); })
              .rfind("sync: the video's optical flow does not vary (1.5 px/frame throughout, or only linearly)", 0) == 0);
    run.sequence.num_frames = 5;
    CHECK(error_of([&] { c3reg::synchronize_sequence(run.sequence, small_options()); }) ==
          "sync: 5 video frames are too few to correlate (need at least 10)");
  }
  SECTION("the command: exit 1, the message, nothing written") {
    const std::string short_log = truncated_log(seq + "/pose.txt", dir / "short.txt", 100);
    const auto r = c3reg_test::run_c3reg("sync " + seq + "/config.yaml --set sequence.pose_log=" + short_log +
                                         " --plot " + (dir / "p.png"));
    CHECK(r.exit_code == 1);
    CHECK(r.output.find(short_log + ": the pose log spans [") != std::string::npos);
    CHECK(!std::filesystem::exists(dir / "p.png"));
  }
}

TEST_CASE("sync: the command prints time_offset_s, plots, and writes it into the config", "[sync]") {
  const std::string seq = sequence_b();
  c3reg_test::TempDir dir("sync_cli");
  // A copy of the config that reads the sequence's files in place, so the fixture's config stays as it is.
  std::ifstream in(seq + "/config.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string key : {"rgb_folder: rgb", "mask: mask.png", "pose_log: pose.txt"}) {
    const std::size_t at = text.find(key);
    REQUIRE(at != std::string::npos);
    const std::size_t colon = key.find(": ");
    text.replace(at, key.size(), key.substr(0, colon + 2) + seq + "/" + key.substr(colon + 2));
  }
  const std::string config = dir / "config.yaml";
  c3reg_test::write_file(config, text);

  auto r = c3reg_test::run_c3reg("sync " + config + " --flow-width 120 --no-write");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  double printed = 0, peak = 0;
  const std::size_t at = r.output.find("\ntime_offset_s: ");
  REQUIRE(at != std::string::npos);
  REQUIRE(std::sscanf(r.output.c_str() + at, "\ntime_offset_s: %lf\npeak_correlation: %lf", &printed, &peak) == 2);
  CHECK(std::abs(printed - (1.0 + kOffsetB)) < kFramePeriod);
  CHECK(peak > 0.9);
  // --no-write wrote nothing: the config is as it was, and no plot appeared beside it.
  CHECK(c3reg::Config::load(config, {}).root()["sequence"]["pose_start_time_s"].as<double>() == 1.0);
  CHECK_FALSE(std::filesystem::exists(dir / "sync.png"));
  CHECK(r.output.find("wrote") == std::string::npos);

  // --json: one object on stdout with the same offset; a plot named by --plot is written even with --no-write.
  // stdout alone (run_shell would add stderr, where the notes go): the braces keep the 2>/dev/null inside.
  r = c3reg_test::run_shell("{ " + std::string(C3REG_BINARY_DIR) + "/bin/c3reg sync " + config +
                            " --flow-width 120 --no-write --json --plot " + (dir / "s1.png") + " 2>/dev/null; }");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(std::count(r.output.begin(), r.output.end(), '\n') == 1);  // one object, one line
  c3reg_test::write_file(dir / "sync.json", r.output);
  CHECK(c3reg_test::run_shell("python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); "
                              "assert abs(d[\"time_offset_s\"] - " + std::to_string(printed) + ") < 1e-5, d; "
                              "assert d[\"config_written\"] == \"\"' " + (dir / "sync.json")).exit_code == 0);
  // Two charts, signals over the correlation curve.
  const cv::Mat plot = cv::imread(dir / "s1.png");
  CHECK(plot.cols == 960);
  CHECK(plot.rows == 880);

  r = c3reg_test::run_c3reg("sync " + config + " --flow-width 120 --around 0.6 --window 0.3 --plot " + (dir / "s2.png"));
  REQUIRE(r.exit_code == 0);
  CHECK(r.output.find("offsets in [0.300000, 0.900000] s") != std::string::npos);
  CHECK(r.output.find("wrote " + config + " (sequence.pose_start_time_s)") != std::string::npos);
  CHECK(std::filesystem::exists(dir / "s2.png"));
  double windowed = 0;
  REQUIRE(std::sscanf(r.output.c_str() + r.output.find("\ntime_offset_s: "), "\ntime_offset_s: %lf", &windowed) == 1);
  CHECK(windowed == Approx(printed).margin(2e-6));
  // The value is in the file now, and the file's comments are kept.
  std::ifstream updated_in(config);
  std::string updated((std::istreambuf_iterator<char>(updated_in)), std::istreambuf_iterator<char>());
  CHECK(updated.rfind("# Synthetic sequence made by c3reg", 0) == 0);
  CHECK(c3reg::Config::load(config, {}).root()["sequence"]["pose_start_time_s"].as<double>() ==
        Approx(windowed).margin(1e-9));
}

TEST_CASE("synth: a stop-and-go trajectory swings its speed between ~0 and twice the set mean", "[sync][synth]") {
  // A straight lumen along z: the simple trajectory's speed is then the speed along the centreline.
  std::vector<Eigen::Vector3d> line;
  for (int k = 0; k <= 1000; ++k) line.emplace_back(0, 0, 0.5 * k);  // 500 mm
  const std::vector<double> radius(line.size(), 20.0);
  std::vector<double> times;
  const double dt = 0.001;
  for (int k = 0; k <= 30000; ++k) times.push_back(k * dt);  // 30 s
  c3reg::synth::TrajectorySettings settings;
  settings.stop_go_period_s = 1.5;
  const auto poses = c3reg::synth::make_trajectory(line, radius, c3reg::synth::TrajectoryType::Simple, times, settings);
  std::vector<double> speed;
  for (std::size_t k = 1; k < poses.size(); ++k)
    speed.push_back((poses[k].translation() - poses[k - 1].translation()).norm() / dt);
  const double v = settings.speed_mm_s;
  const double mean = (poses.back().translation() - poses.front().translation()).norm() / 30;
  CHECK(mean == Approx(v).epsilon(0.02));  // the warped clock keeps time on average: |u - t| < (P + gP) / 2π
  CHECK(*std::max_element(speed.begin(), speed.end()) <= 2 * v * (1 + 1e-6));
  CHECK(*std::max_element(speed.begin(), speed.end()) > 1.8 * v);
  CHECK(*std::min_element(speed.begin(), speed.end()) < 0.25 * v);
  // Not periodic at either period: a shift by P or gP does not reproduce the profile.
  for (double period : {1.5, 1.5 * (1 + std::sqrt(5.0)) / 2}) {
    double largest = 0;
    const std::size_t shift = static_cast<std::size_t>(std::lround(period / dt));
    for (std::size_t k = 0; k + shift < speed.size(); ++k) largest = std::max(largest, std::abs(speed[k + shift] - speed[k]));
    CHECK(largest > 0.5 * v);
  }
  settings.stop_go_period_s = -1;
  CHECK_THROWS_WITH(c3reg::synth::make_trajectory(line, radius, c3reg::synth::TrajectoryType::Simple, times, settings),
                    "make_trajectory: stop_go_period_s must be >= 0");
}
