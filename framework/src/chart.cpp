// Chart drawing: paints a laid-out line or bar chart (grid, data, axes, text, legend) on white with OpenCV imgproc.
#include "c3reg/chart.h"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "chart_style.h"

namespace c3reg::chart {
namespace {

// Data lines and markers are placed to 1/16 px (cv:: drawing's `shift`), so anti-aliasing shows where a value
// falls between pixels instead of rounding it to one.
constexpr int kShift = 4;
constexpr double kSubpixels = 1 << kShift;
cv::Point fixed(double x, double y) {
  return {static_cast<int>(std::lround(x * kSubpixels)), static_cast<int>(std::lround(y * kSubpixels))};
}

void thin_line(cv::Mat& image, double x0, double y0, double x1, double y1, const cv::Scalar& colour, int thickness) {
  cv::line(image, fixed(x0, y0), fixed(x1, y1), colour, thickness, cv::LINE_AA, kShift);
}

// Marker shapes cycle with the series, 5 against 8 colours: no two of the first 40 series share both, and the
// lines stay apart in a grey print.
void marker(cv::Mat& image, size_t series, double x, double y, int radius, const cv::Scalar& colour) {
  const double r = radius;
  std::vector<cv::Point> corners;
  switch (series % 5) {
    case 0:
      cv::circle(image, fixed(x, y), static_cast<int>(std::lround(r * kSubpixels)), colour, cv::FILLED, cv::LINE_AA,
                 kShift);
      return;
    case 1:  // square, a little smaller so that its area matches the circle's
      corners = {fixed(x - 0.9 * r, y - 0.9 * r), fixed(x + 0.9 * r, y - 0.9 * r), fixed(x + 0.9 * r, y + 0.9 * r),
                 fixed(x - 0.9 * r, y + 0.9 * r)};
      break;
    case 2:  // triangle up
      corners = {fixed(x, y - 1.3 * r), fixed(x + 1.15 * r, y + 0.75 * r), fixed(x - 1.15 * r, y + 0.75 * r)};
      break;
    case 3:  // diamond
      corners = {fixed(x, y - 1.25 * r), fixed(x + 1.25 * r, y), fixed(x, y + 1.25 * r), fixed(x - 1.25 * r, y)};
      break;
    default:  // triangle down
      corners = {fixed(x, y + 1.3 * r), fixed(x + 1.15 * r, y - 0.75 * r), fixed(x - 1.15 * r, y - 0.75 * r)};
  }
  cv::fillConvexPoly(image, corners, colour, cv::LINE_AA, kShift);
}

// A vertical whisker from row y0 to y1 with caps `cap_half` px either side.
void whisker(cv::Mat& image, double x, double y0, double y1, double cap_half, const cv::Scalar& colour,
             int thickness) {
  thin_line(image, x, y0, x, y1, colour, thickness);
  for (const double y : {y0, y1}) thin_line(image, x - cap_half, y, x + cap_half, y, colour, thickness);
}

// Whisker ends of value i: the low and high rows, or the centre's row for a side that has none.
std::pair<double, double> spread_rows(const Series& s, size_t i, const Axis& y) {
  const double centre = y.to_px(s.y[i]);
  const auto row = [&](const std::vector<double>& v) {
    return v.empty() || std::isnan(v[i]) ? centre : y.to_px(v[i]);
  };
  return {row(s.y_low), row(s.y_high)};
}

// Log axes get faint lines at 2..9 times each power of ten that carries no tick, so that the eye can interpolate.
std::vector<double> log_minor_values(const Axis& y, const std::vector<double>& ticks) {
  std::vector<double> values;
  const int first = static_cast<int>(std::floor(std::log10(y.lo)));
  const int last = static_cast<int>(std::ceil(std::log10(y.hi)));
  for (int e = first; e <= last; ++e)
    for (int m = 2; m <= 9; ++m) {
      const double v = m * std::pow(10.0, e);
      const auto same = [&](double t) { return std::abs(t - v) < 1e-9 * v; };
      if (v > y.lo && v < y.hi && std::none_of(ticks.begin(), ticks.end(), same)) values.push_back(v);
    }
  return values;
}

void draw_grid(cv::Mat& image, const Layout& L, bool vertical) {
  const cv::Rect& p = L.plot_px;
  if (L.y.log)
    for (const double v : log_minor_values(L.y, L.y_ticks)) {
      const double row = L.y.to_px(v);
      thin_line(image, p.x, row, p.br().x - 1, row, kMinorGridColour, 1);
    }
  for (const double t : L.y_ticks) thin_line(image, p.x, L.y.to_px(t), p.br().x - 1, L.y.to_px(t), kGridColour, 1);
  if (vertical)
    for (const double t : L.x_ticks) thin_line(image, L.x.to_px(t), p.y, L.x.to_px(t), p.br().y - 1, kGridColour, 1);
}

// Spines along the left and bottom of the plot, ticks with their labels, the title and axis labels. Drawn before
// the data, so that a marker on an axis stays whole.
void draw_frame(cv::Mat& image, const Layout& L, const std::string& title, const std::string& x_label,
                const std::string& y_label) {
  const Style st = style(L.size_scale);
  const cv::Rect& p = L.plot_px;
  const int bottom_row = p.br().y - 1;
  cv::line(image, {p.x, p.y}, {p.x, bottom_row}, kSpineColour, 1, cv::LINE_AA);
  cv::line(image, {p.x, bottom_row}, {p.br().x - 1, bottom_row}, kSpineColour, 1, cv::LINE_AA);
  for (const double t : L.y_ticks) {
    const double row = L.y.to_px(t);
    thin_line(image, p.x - st.tick_len, row, p.x, row, kSpineColour, 1);
    put_text(image, tick_label(t, L.y_step), {p.x - st.tick_len - st.gap, static_cast<int>(std::lround(row))},
             Align::kEnd, Align::kCentre, kTextFont, st.tick_font, kTextColour);
  }
  for (const double t : L.x_ticks) {
    const double column = L.x.to_px(t);
    thin_line(image, column, bottom_row, column, bottom_row + st.tick_len, kSpineColour, 1);
    put_text(image, tick_label(t, L.x_step), {static_cast<int>(std::lround(column)), bottom_row + st.tick_len + st.gap},
             Align::kCentre, Align::kStart, kTextFont, st.tick_font, kTextColour);
  }
  if (!title.empty())
    put_text(image, title, {image.cols / 2, L.title_baseline_px}, Align::kCentre, Align::kEnd, kTitleFont,
             L.title_font_scale, kTextColour);
  if (!x_label.empty())
    put_text(image, x_label, {p.x + p.width / 2, image.rows - st.pad}, Align::kCentre, Align::kEnd, kTextFont,
             st.label_font, kTextColour);
  if (!y_label.empty())
    put_text_upward(image, y_label, {st.pad + line_height(kTextFont, st.label_font) / 2, p.y + p.height / 2},
                    kTextFont, st.label_font, kTextColour);
  if (!L.has_data)
    put_text(image, "no data", {p.x + p.width / 2, p.y + p.height / 2}, Align::kCentre, Align::kCentre, kTextFont,
             st.label_font, cv::Scalar(150, 150, 150));
}

// Each entry: a swatch (a line with its marker, or a bar's colour) and the series label after it.
void draw_legend(cv::Mat& image, const Layout& L, const std::vector<Series>& series, bool bars) {
  const Style st = style(L.size_scale);
  const int cap = text_size("A", kTextFont, st.tick_font).height;
  for (const LegendEntry& e : L.legend) {
    const cv::Scalar colour = series_colour(e.series);
    const int swatch = st.swatch_width(bars);
    const double mid_y = e.origin_px.y + cap / 2.0;
    if (bars) {
      const int top = static_cast<int>(std::lround(mid_y - swatch / 2.0));
      cv::rectangle(image, cv::Rect(e.origin_px.x, top, swatch, swatch), colour, cv::FILLED);
    } else {
      thin_line(image, e.origin_px.x, mid_y, e.origin_px.x + swatch, mid_y, colour, st.line_thickness);
      marker(image, e.series, e.origin_px.x + swatch / 2.0, mid_y, st.marker_radius, colour);
    }
    put_text(image, series[e.series].label, {e.origin_px.x + swatch + st.gap, e.origin_px.y}, Align::kStart,
             Align::kStart, kTextFont, st.tick_font, kTextColour);
  }
}

bool has_spread(const Series& s) { return !s.y_low.empty() || !s.y_high.empty(); }

}  // namespace

cv::Scalar series_colour(size_t i) {
  // Okabe & Ito (2008), as BGR: blue, vermillion, bluish green, reddish purple, orange, sky blue, black, yellow.
  static const cv::Scalar kPalette[] = {{178, 114, 0},  {0, 94, 213},   {115, 158, 0}, {167, 121, 204},
                                        {0, 159, 230},  {233, 180, 86}, {0, 0, 0},     {66, 228, 240}};
  return kPalette[i % (sizeof kPalette / sizeof kPalette[0])];
}

cv::Mat draw(const LineChart& chart, int width_px, int height_px) {
  const Layout L = layout(chart, width_px, height_px);
  const Style st = style(L.size_scale);
  cv::Mat image(height_px, width_px, CV_8UC3, kWhite);
  draw_grid(image, L, true);
  draw_frame(image, L, chart.title, chart.x_label, chart.y_label);

  // Whiskers of several series at one x would hide each other: then each series steps a few pixels sideways.
  const size_t n = chart.series.size();
  const bool dodge = n > 1 && std::any_of(chart.series.begin(), chart.series.end(), has_spread);
  const double x_gap_px = chart.x.size() > 1 ? (L.x.to_px(chart.x[1]) - L.x.to_px(chart.x[0])) : L.plot_px.width;
  const double dodge_px = dodge ? std::min(5 * L.size_scale, 0.5 * x_gap_px / n) : 0;
  const int whisker_thickness = std::max(1, static_cast<int>(std::lround(L.size_scale)));
  for (size_t k = 0; k < n; ++k) {
    const Series& s = chart.series[k];
    const cv::Scalar colour = series_colour(k);
    const double offset = (k - (n - 1) / 2.0) * dodge_px;
    const auto column = [&](size_t i) { return L.x.to_px(chart.x[i]) + offset; };
    for (size_t i = 0; i < s.y.size(); ++i) {
      if (std::isnan(s.y[i]) || !has_spread(s)) continue;
      const auto [low, high] = spread_rows(s, i, L.y);
      whisker(image, column(i), low, high, st.marker_radius, colour, whisker_thickness);
    }
    // A NaN breaks the line: joining its neighbours would claim a value that was never measured.
    for (size_t i = 1; i < s.y.size(); ++i)
      if (!std::isnan(s.y[i - 1]) && !std::isnan(s.y[i]))
        thin_line(image, column(i - 1), L.y.to_px(s.y[i - 1]), column(i), L.y.to_px(s.y[i]), colour,
                  st.line_thickness);
    for (size_t i = 0; i < s.y.size(); ++i)
      if (!std::isnan(s.y[i])) marker(image, k, column(i), L.y.to_px(s.y[i]), st.marker_radius, colour);
  }
  draw_legend(image, L, chart.series, false);
  return image;
}

cv::Mat draw(const BarChart& chart, int width_px, int height_px) {
  const Layout L = layout(chart, width_px, height_px);
  const Style st = style(L.size_scale);
  cv::Mat image(height_px, width_px, CV_8UC3, kWhite);
  draw_grid(image, L, false);
  draw_frame(image, L, chart.title, "", chart.y_label);

  // Bars rise from 0, or from the bottom of a log axis (which has no 0). Whole pixels keep their edges crisp.
  const double base_row = L.y.log ? L.y.px_lo : L.y.to_px(0);
  const double inset = L.bar_width_px > 6 ? 1 : 0;  // a white seam between neighbouring bars of one group
  const int whisker_thickness = std::max(1, static_cast<int>(std::lround(L.size_scale)));
  for (size_t g = 0; g < chart.groups.size(); ++g)
    for (size_t k = 0; k < chart.series.size(); ++k) {
      const Series& s = chart.series[k];
      if (std::isnan(s.y[g])) continue;
      const double centre = L.bar_centre_px(static_cast<int>(g), static_cast<int>(k));
      const int x0 = static_cast<int>(std::lround(centre - L.bar_width_px / 2 + inset));
      const int x1 = static_cast<int>(std::lround(centre + L.bar_width_px / 2 - inset)) - 1;
      const int top = static_cast<int>(std::lround(std::min(L.y.to_px(s.y[g]), base_row)));
      const int bottom = static_cast<int>(std::lround(std::max(L.y.to_px(s.y[g]), base_row)));
      cv::rectangle(image, cv::Point(x0, top), cv::Point(std::max(x0, x1), bottom), series_colour(k), cv::FILLED);
    }
  // Whiskers after all bars, so that a tall neighbour never covers one.
  for (size_t g = 0; g < chart.groups.size(); ++g)
    for (size_t k = 0; k < chart.series.size(); ++k) {
      const Series& s = chart.series[k];
      if (std::isnan(s.y[g]) || !has_spread(s)) continue;
      const double centre = L.bar_centre_px(static_cast<int>(g), static_cast<int>(k));
      const auto [low, high] = spread_rows(s, g, L.y);
      whisker(image, centre, low, high, std::min(6 * L.size_scale, L.bar_width_px / 4), kWhiskerColour,
              whisker_thickness);
    }

  const int label_top = L.plot_px.br().y - 1 + st.tick_len + st.gap;
  for (size_t g = 0; g < L.group_labels.size(); ++g) {
    const FittedLabel& label = L.group_labels[g];
    const int column = static_cast<int>(std::lround(L.x.to_px(static_cast<double>(g))));
    const int step = line_height(kTextFont, label.font_scale);
    for (size_t line = 0; line < label.lines.size(); ++line)
      put_text(image, label.lines[line], {column, label_top + static_cast<int>(line) * step}, Align::kCentre,
               Align::kStart, kTextFont, label.font_scale, kTextColour);
  }
  draw_legend(image, L, chart.series, true);
  return image;
}

}  // namespace c3reg::chart
