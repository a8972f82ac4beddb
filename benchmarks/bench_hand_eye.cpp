// Accuracy of `c3reg calibrate handeye` on synthetic pairs: how far Park & Martin's and the refined X are from the
// true X over many seeds, and the residuals, at one noise level.
// Usage: bench_hand_eye NOISE_DEG NOISE_MM [PAIRS=18] [SEEDS=200] [ROTATION_WEIGHT_MM_PER_RAD=100]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "c3reg/machine.h"
#include "c3reg/recording/hand_eye_calibration.h"
#include "c3reg/recording/hand_eye_pairs.h"

namespace {

double quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

struct Errors {
  std::vector<double> deg, mm;
  void add(const c3reg::PoseResidual& r) {
    deg.push_back(r.rotation_deg);
    mm.push_back(r.translation_mm);
  }
  void print(const char* name) const {
    std::printf("%-28s rotation median %.4f p95 %.4f max %.4f deg; translation median %.3f p95 %.3f max %.3f mm\n", name,
                quantile(deg, 0.5), quantile(deg, 0.95), quantile(deg, 1), quantile(mm, 0.5), quantile(mm, 0.95),
                quantile(mm, 1));
  }
};

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s NOISE_DEG NOISE_MM [PAIRS=18] [SEEDS=200] [ROTATION_WEIGHT=100]\n", argv[0]);
    return 2;
  }
  c3reg::HandEyeSynthSettings s;
  s.noise_rotation_deg = std::atof(argv[1]);
  s.noise_translation_mm = std::atof(argv[2]);
  s.count = argc > 3 ? std::atoi(argv[3]) : 18;
  const int seeds = argc > 4 ? std::atoi(argv[4]) : 200;
  c3reg::HandEyeOptions options;
  if (argc > 5) options.rotation_weight_mm_per_rad = std::atof(argv[5]);

  Errors pm_X, refined_X, pm_motion_rms, refined_motion_rms, pm_pose_rms, refined_pose_rms;
  int cost_rose = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    s.seed = static_cast<uint64_t>(seed);
    const c3reg::HandEyeSynth synth = c3reg::synthesize_hand_eye_pairs(s);
    const c3reg::HandEyeCalibration c = c3reg::calibrate_hand_eye(synth.pairs, options, "synthetic");
    pm_X.add(c3reg::pose_residual(synth.X, c.park_martin.hand_eye.X));
    refined_X.add(c3reg::pose_residual(synth.X, c.refined.hand_eye.X));
    pm_motion_rms.add({c.park_martin.motion_stats.rms_deg, c.park_martin.motion_stats.rms_mm});
    refined_motion_rms.add({c.refined.motion_stats.rms_deg, c.refined.motion_stats.rms_mm});
    pm_pose_rms.add({c.park_martin.pose_stats.rms_deg, c.park_martin.pose_stats.rms_mm});
    refined_pose_rms.add({c.refined.pose_stats.rms_deg, c.refined.pose_stats.rms_mm});
    if (c.refined.cost > c.park_martin.cost) ++cost_rose;
  }
  std::printf("hand-eye on %s, %s\n", c3reg::machine_summary().c_str(), c3reg::utc_timestamp().c_str());
  std::printf("noise on B: %.3f deg, %.3f mm per axis; %d pairs; seeds 1-%d; rotation weight %.1f mm/rad\n",
              s.noise_rotation_deg, s.noise_translation_mm, s.count, seeds, options.rotation_weight_mm_per_rad);
  pm_X.print("X error, Park & Martin:");
  refined_X.print("X error, refined:");
  pm_motion_rms.print("AX=XB RMS, Park & Martin:");
  refined_motion_rms.print("AX=XB RMS, refined:");
  pm_pose_rms.print("eq. 2 RMS, Park & Martin:");
  refined_pose_rms.print("eq. 2 RMS, refined:");
  std::printf("seeds where the refinement raised the cost: %d (mean AX=XB RMS %.3f -> %.3f mm)\n", cost_rose,
              mean(pm_motion_rms.mm), mean(refined_motion_rms.mm));
  return 0;
}
