// Chart axes: round tick values (1-2-5 steps, decades on a log axis), their labels, and value -> pixel mapping.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "c3reg/chart.h"
#include "c3reg/error.h"

namespace c3reg::chart {
namespace {

// m * 10^e, correctly rounded: dividing by an exact power of ten for e < 0 gives 0.1 and 0.2, not
// 0.30000000000000004-style products, so tick values compare and print cleanly.
double scaled(double m, int e) { return e >= 0 ? m * std::pow(10.0, e) : m / std::pow(10.0, -e); }

// Slack for floating-point noise when a range end sits on a tick (0.6 / 0.2 = 2.9999999999999996).
constexpr double kTickSlack = 1e-9;

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int max_ticks) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
    fail("nice_ticks: the range [" + number_text(lo) + ", " + number_text(hi) + "] must be finite with lo < hi");
  // Two ticks cannot cover a range around 0 with one step (it takes -step, 0, step): 3 is the least that always
  // ends the search below while the step is still comparable to the range, which the slack assumes.
  if (max_ticks < 3) fail("nice_ticks: max_ticks = " + std::to_string(max_ticks) + ": must be >= 3");
  // The step that would split the range into max_ticks - 1 equal parts is a lower bound; start one decade below
  // it and take the first 1-2-5 step whose covering ticks are few enough.
  const int e0 = static_cast<int>(std::floor(std::log10((hi - lo) / (max_ticks - 1)))) - 1;
  for (int e = e0;; ++e)
    for (const double m : {1.0, 2.0, 5.0}) {
      const double step = scaled(m, e);
      const double first = std::floor(lo / step + kTickSlack);
      const double last = std::ceil(hi / step - kTickSlack);
      if (last - first + 1 > max_ticks) continue;
      std::vector<double> ticks;
      for (double i = first; i <= last; ++i) ticks.push_back(scaled(i * m, e));
      return ticks;
    }
}

std::vector<double> log_ticks(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo > 0) || !(lo < hi))
    fail("log_ticks: the range [" + number_text(lo) + ", " + number_text(hi) + "] must be finite with 0 < lo < hi");
  const int d_lo = static_cast<int>(std::floor(std::log10(lo) + kTickSlack));
  const int d_hi = static_cast<int>(std::ceil(std::log10(hi) - kTickSlack));
  std::vector<double> ticks;
  if (d_hi - d_lo <= 3) {
    // Few decades leave room for 2 and 5 between them; keep only the ticks from the last one <= lo to the
    // first one >= hi, so that the axis does not run on to the next power of ten for nothing.
    for (int e = d_lo; e <= d_hi; ++e)
      for (const double m : {1.0, 2.0, 5.0}) ticks.push_back(scaled(m, e));
    const double slack = 1 + kTickSlack;
    const auto first = std::upper_bound(ticks.begin(), ticks.end(), lo * slack) - 1;
    const auto last = std::lower_bound(ticks.begin(), ticks.end(), hi / slack);
    return std::vector<double>(first, last + 1);
  }
  const int every = (d_hi - d_lo + 9) / 10;  // decades per tick: at most 11 ticks
  const int first = static_cast<int>(std::floor(static_cast<double>(d_lo) / every)) * every;
  for (int e = first; e < d_hi + every; e += every) ticks.push_back(scaled(1, e));
  return ticks;
}

std::string tick_label(double value, double step) {
  char text[40];
  if (step <= 0 || std::abs(value) >= 1e6 || step < 1e-4) {
    std::snprintf(text, sizeof text, "%g", value);
  } else {
    // A step of m * 10^e needs max(0, -e) decimals: 0.2 -> 1, 0.05 -> 2, 20 -> 0.
    const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + kTickSlack)));
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
  }
  return text;
}

double Axis::to_px(double v) const {
  if (std::isnan(v)) return v;
  if (log) {
    if (v <= 0) return std::nan("");
    return px_lo + (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) * (px_hi - px_lo);
  }
  return px_lo + (v - lo) / (hi - lo) * (px_hi - px_lo);
}

}  // namespace c3reg::chart
