// What the renderer benchmarks share: the median time of a call, and C3VD's Olympus camera at a scale.
#pragma once

#include <algorithm>
#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include "c3reg/camera_model.h"
#include "olympus_cf_hq190l.h"
#include "omni_camera.h"

namespace c3reg::bench {

// Median wall time in ms of `repetitions` calls, after one untimed call (caches, first touch of buffers, and the
// raster renderer's binning of a new ray table).
inline double median_ms(const std::function<void()>& run, int repetitions) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> ms;
  run();
  for (int r = 0; r < repetitions; ++r) {
    const auto t0 = Clock::now();
    run();
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + ms.size() / 2, ms.end());
  return ms[ms.size() / 2];
}

// The CF-HQ190L omni model of the dataset, scaled by `scale` (0.125 = the first registration stage of 1350-px video).
inline std::shared_ptr<const CameraModel> olympus_camera(double scale) {
  namespace oly = olympus_cf_hq190l;
  auto full = std::make_shared<OmniCamera>(oly::kWidthPx, oly::kHeightPx, oly::kCxPx, oly::kCyPx, oly::kA0, oly::kA2,
                                           oly::kA3, oly::kA4, oly::kC, oly::kD, oly::kE, StretchConvention::Paper);
  if (scale == 1) return full;
  return std::make_shared<ScaledCamera>(full, scale);
}

}  // namespace c3reg::bench
