// Chart layout: refuses malformed charts, then finds the value ranges, ticks and margins, so that draw() only paints
// and tests can predict every pixel position.
#include <algorithm>
#include <cmath>
#include <limits>

#include "c3reg/chart.h"
#include "c3reg/error.h"
#include "chart_style.h"

namespace c3reg::chart {
namespace {

constexpr int kMinWidthPx = 320, kMinHeightPx = 200;
// Share of a bar chart's group slot that its bars fill (the rest separates groups), and the widest bar: one bar
// in a wide slot would otherwise read as a wall.
constexpr double kBarsShareOfSlot = 0.8;
constexpr double kMaxBarWidthPx = 90;
// The x axis of a line chart runs this share of its tick span past the outer ticks, so that end markers and
// whiskers do not sit on the y axis.
constexpr double kLineXPadding = 0.04;

std::string chart_name(const std::string& title) { return title.empty() ? "chart" : "chart \"" + title + "\""; }

std::string series_name(const Series& s, size_t index) {
  return "series " + std::to_string(index) + (s.label.empty() ? "" : " (\"" + s.label + "\")");
}

void check_values(const std::string& where, const char* array, const std::vector<double>& values, bool log_y) {
  for (size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    if (std::isinf(v)) fail(where + ": " + array + "[" + std::to_string(i) + "] is infinite; NaN marks no value");
    if (log_y && v <= 0)
      fail(where + ": " + array + "[" + std::to_string(i) + "] = " + number_text(v) +
           ": a log y axis needs values > 0 (NaN marks no value)");
  }
}

// `count` values per series: one per x position or group, named by `per` in the message.
void check_series(const std::string& chart, const std::vector<Series>& series, size_t count, const char* per,
                  bool log_y) {
  if (series.empty()) fail(chart + ": has no series");
  for (size_t k = 0; k < series.size(); ++k) {
    const Series& s = series[k];
    const std::string where = chart + ": " + series_name(s, k);
    if (s.y.size() != count)
      fail(where + " has " + std::to_string(s.y.size()) + " values, but there are " + std::to_string(count) + " " +
           per);
    for (const auto& [array, values] : {std::make_pair("y_low", &s.y_low), std::make_pair("y_high", &s.y_high)})
      if (!values->empty() && values->size() != count)
        fail(where + ": " + array + " has " + std::to_string(values->size()) + " values, but y has " +
             std::to_string(count) + " (leave it empty for no spread)");
    check_values(where, "y", s.y, log_y);
    check_values(where, "y_low", s.y_low, log_y);
    check_values(where, "y_high", s.y_high, log_y);
  }
}

void check_size(const std::string& chart, int width_px, int height_px) {
  if (width_px < kMinWidthPx || height_px < kMinHeightPx)
    fail(chart + ": an image of " + std::to_string(width_px) + " x " + std::to_string(height_px) +
         " px is too small (at least " + std::to_string(kMinWidthPx) + " x " + std::to_string(kMinHeightPx) + ")");
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (std::isnan(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

// What the y axis must show: every drawn value, whiskers included (a whisker without its centre is not drawn).
Range y_range(const std::vector<Series>& series) {
  Range r;
  for (const Series& s : series)
    for (size_t i = 0; i < s.y.size(); ++i) {
      if (std::isnan(s.y[i])) continue;
      r.add(s.y[i]);
      if (!s.y_low.empty()) r.add(s.y_low[i]);
      if (!s.y_high.empty()) r.add(s.y_high[i]);
    }
  return r;
}

// A range of one value still needs a span for its ticks: a tenth of it either side (1 around 0, double or half on
// a log axis).
Range widened(Range r, bool log) {
  if (r.lo < r.hi) return r;
  const double v = r.lo;
  if (log) return {v / 2, v * 2};
  const double d = v == 0 ? 1 : std::abs(v) / 10;
  return {v - d, v + d};
}

// Title (shrunk to fit the width) and legend (entries flowing into centred rows) along the top; returns the
// first row below them.
int place_title_and_legend(Layout& L, const std::string& title, const std::vector<Series>& series, bool bars,
                           int width_px, const Style& st) {
  int y = st.pad;
  L.title_font_scale = st.title_font;
  if (!title.empty()) {
    const int room = width_px - 2 * st.pad;
    const int title_width = text_size(title, kTitleFont, st.title_font).width;
    if (title_width > room) L.title_font_scale = std::max(st.tick_font, st.title_font * room / title_width);
    L.title_baseline_px = y + text_size("Ag", kTitleFont, L.title_font_scale).height;
    y += line_height(kTitleFont, L.title_font_scale) + st.gap;
  }
  const int row_height = line_height(kTextFont, st.tick_font) + st.gap;
  const int spacing = 3 * st.gap;
  std::vector<std::vector<std::pair<int, int>>> rows(1);  // per row: (series, entry width)
  int row_width = 0;
  for (size_t k = 0; k < series.size(); ++k) {
    if (series[k].label.empty()) continue;
    const int w = st.swatch_width(bars) + st.gap + text_size(series[k].label, kTextFont, st.tick_font).width;
    if (!rows.back().empty() && row_width + spacing + w > width_px - 2 * st.pad) {
      rows.emplace_back();
      row_width = 0;
    }
    row_width += (rows.back().empty() ? 0 : spacing) + w;
    rows.back().emplace_back(static_cast<int>(k), w);
  }
  for (const auto& row : rows) {
    if (row.empty()) continue;
    int total = -spacing;
    for (const auto& entry : row) total += entry.second + spacing;
    int x = (width_px - total) / 2;
    for (const auto& [k, w] : row) {
      L.legend.push_back({k, cv::Point(x, y)});
      x += w + spacing;
    }
    y += row_height;
  }
  return y + st.gap;
}

// The y axis for data `range` over plot rows [top, bottom_row]: ticks about every 50 px (scaled), axis ends on the
// outer ticks. Returns the left margin the tick labels and the y label need.
int place_y_axis(Layout& L, Range range, bool log_y, bool from_zero, int top, int bottom_row,
                 const std::string& y_label, const Style& st) {
  L.has_data = !range.empty();
  if (range.empty()) range = log_y ? Range{1, 10} : Range{0, 1};
  if (from_zero && !log_y) range = {std::min(range.lo, 0.0), std::max(range.hi, 0.0)};
  range = widened(range, log_y);
  const int plot_height = bottom_row - top + 1;
  const int max_ticks = std::clamp(static_cast<int>(plot_height / (50 * L.size_scale)) + 1, 3, 10);
  L.y_ticks = log_y ? log_ticks(range.lo, range.hi) : nice_ticks(range.lo, range.hi, max_ticks);
  L.y_step = log_y ? 0 : L.y_ticks[1] - L.y_ticks[0];
  L.y = Axis{L.y_ticks.front(), L.y_ticks.back(), log_y, static_cast<double>(bottom_row), static_cast<double>(top)};
  int label_width = 0;
  for (const double t : L.y_ticks)
    label_width = std::max(label_width, text_size(tick_label(t, L.y_step), kTextFont, st.tick_font).width);
  const int y_label_width = y_label.empty() ? 0 : line_height(kTextFont, st.label_font) + st.gap;
  return st.pad + y_label_width + label_width + st.gap + st.tick_len;
}

void set_plot_rect(Layout& L, int left, int top, int right, int bottom) {
  L.plot_px = cv::Rect(left, top, std::max(1, right - left), std::max(1, bottom - top));
}

// What both kinds of chart share: refuses bad series and sizes, then sets the scale and places the title and
// legend. *top is the first row below them.
Layout start_layout(const std::string& name, const std::string& title, const std::vector<Series>& series,
                    size_t count, const char* per, bool log_y, bool bars, int width_px, int height_px, int* top) {
  check_series(name, series, count, per, log_y);
  check_size(name, width_px, height_px);
  Layout L;
  L.size_scale = std::clamp(std::min(width_px / 960.0, height_px / 600.0), 0.5, 3.0);
  *top = place_title_and_legend(L, title, series, bars, width_px, style(L.size_scale));
  return L;
}

}  // namespace

double Layout::bar_centre_px(int group, int series) const {
  return x.to_px(group) + (series - (bar_count - 1) / 2.0) * bar_width_px;
}

Layout layout(const LineChart& chart, int width_px, int height_px) {
  const std::string name = chart_name(chart.title);
  if (chart.x.empty()) fail(name + ": has no x positions");
  for (size_t i = 0; i < chart.x.size(); ++i) {
    if (!std::isfinite(chart.x[i])) fail(name + ": x[" + std::to_string(i) + "] is not a finite number");
    if (i > 0 && !(chart.x[i] > chart.x[i - 1]))
      fail(name + ": x[" + std::to_string(i) + "] = " + number_text(chart.x[i]) + " does not exceed x[" +
           std::to_string(i - 1) + "] = " + number_text(chart.x[i - 1]) + ": x positions must increase");
  }
  int top = 0;
  Layout L = start_layout(name, chart.title, chart.series, chart.x.size(), "x positions", chart.log_y, false,
                          width_px, height_px, &top);
  const Style st = style(L.size_scale);
  const int below_axis = st.tick_len + st.gap + line_height(kTextFont, st.tick_font) +
                         (chart.x_label.empty() ? 0 : st.gap + line_height(kTextFont, st.label_font)) + st.pad;
  const int bottom = height_px - below_axis;
  const int left = place_y_axis(L, y_range(chart.series), chart.log_y, false, top, bottom - 1, chart.y_label, st);
  // The last x tick label may reach past the plot by half its width; the x padding leaves most of that room.
  set_plot_rect(L, left, top, width_px - 2 * st.pad, bottom);

  Range x{chart.x.front(), chart.x.back()};
  x = widened(x, false);
  // As many ticks as fit with their labels two gaps apart, at most 12.
  // Counts (K = 1, 3, 5) read wrong at 1.5 or 2.5: when every x is whole, ticks are too.
  const bool whole_x = std::all_of(chart.x.begin(), chart.x.end(), [](double v) { return v == std::round(v); });
  for (int max_ticks = 12;; --max_ticks) {
    L.x_ticks = nice_ticks(x.lo, x.hi, max_ticks);
    if (whole_x && L.x_ticks[1] - L.x_ticks[0] < 1) {
      L.x_ticks.clear();
      for (double t = std::floor(x.lo); t <= std::ceil(x.hi); ++t) L.x_ticks.push_back(t);
    }
    L.x_step = L.x_ticks[1] - L.x_ticks[0];
    const double span = L.x_ticks.back() - L.x_ticks.front();
    L.x = Axis{L.x_ticks.front() - kLineXPadding * span, L.x_ticks.back() + kLineXPadding * span, false,
               static_cast<double>(L.plot_px.x), static_cast<double>(L.plot_px.br().x - 1)};
    int widest = 0;
    for (const double t : L.x_ticks)
      widest = std::max(widest, text_size(tick_label(t, L.x_step), kTextFont, st.tick_font).width);
    if (max_ticks == 3 || L.x.to_px(L.x_ticks[1]) - L.x.to_px(L.x_ticks[0]) >= widest + 2 * st.gap) return L;
  }
}

Layout layout(const BarChart& chart, int width_px, int height_px) {
  const std::string name = chart_name(chart.title);
  if (chart.groups.empty()) fail(name + ": has no groups");
  int top = 0;
  Layout L = start_layout(name, chart.title, chart.series, chart.groups.size(), "groups", chart.log_y, true,
                          width_px, height_px, &top);
  const Style st = style(L.size_scale);
  const int groups = static_cast<int>(chart.groups.size());
  const Range range = y_range(chart.series);
  // Group names are what a reader looks for first: a little larger than tick labels, down to 60 % of that.
  const double base_scale = st.tick_font * 1.1, min_scale = 0.6 * base_scale;
  // The group labels' height depends on the slot width, which depends on the y tick labels' width, which depends
  // on the plot height. So reserve one line (at base_scale, the largest), fit the labels, and reserve more lines
  // until they fit: the room only grows, up to fit_label's 3 lines, so this ends.
  int label_lines = 1;
  for (;;) {
    const int below_axis = st.tick_len + st.gap + label_lines * line_height(kTextFont, base_scale) + st.pad;
    const int bottom = height_px - below_axis;
    const int left = place_y_axis(L, range, chart.log_y, true, top, bottom - 1, chart.y_label, st);
    set_plot_rect(L, left, top, width_px - 2 * st.pad, bottom);
    const double slot = static_cast<double>(L.plot_px.width) / groups;
    // Labels of neighbouring groups keep a gap between them; all share the smallest scale any of them needed.
    const int label_room = std::max(1, static_cast<int>(slot) - st.gap);
    double common = base_scale;
    for (const std::string& g : chart.groups)
      common = std::min(common, fit_label(g, label_room, base_scale, min_scale).font_scale);
    L.group_labels.clear();
    int lines = 1;
    for (const std::string& g : chart.groups) {
      L.group_labels.push_back(fit_label(g, label_room, common, common));
      lines = std::max(lines, static_cast<int>(L.group_labels.back().lines.size()));
    }
    if (lines <= label_lines) break;
    label_lines = lines;
  }
  L.x = Axis{-0.5, groups - 0.5, false, static_cast<double>(L.plot_px.x), static_cast<double>(L.plot_px.br().x)};
  L.bar_count = static_cast<int>(chart.series.size());
  const double slot = static_cast<double>(L.plot_px.width) / groups;
  L.bar_width_px = std::min(kBarsShareOfSlot * slot / L.bar_count, kMaxBarWidthPx * L.size_scale);
  return L;
}

}  // namespace c3reg::chart
