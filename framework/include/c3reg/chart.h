// PNG-ready charts of sweep results (error in deg or mm per loss, per keyframe count K, per trajectory type),
// drawn with OpenCV imgproc alone so that the sweep runner needs no plotting library. A chart is plain data; draw()
// validates it, lays it out and paints a white BGR image. The axis and layout helpers are public so that tests can
// predict where a value lands in the image.
//
// Text is drawn with the Hershey fonts, which know ASCII only: write "deg", not the degree sign.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace c3reg::chart {

// One line of a line chart, or one bar colour of a bar chart.
struct Series {
  std::string label;             // legend text; empty = not in the legend
  std::vector<double> y;         // one value per x position (line) or per group (bar); NaN = no value, not drawn
  std::vector<double> y_low;     // optional spread drawn as whiskers (e.g. quartiles): empty, or one per y;
  std::vector<double> y_high;    //   a NaN end draws no whisker on that side
};

// Each series is a line with markers (shapes differ as well as colours) and whiskers for its spread; when several
// series have spreads, each steps a few pixels sideways so that whiskers at one x do not hide each other. A NaN
// breaks the line.
struct LineChart {
  std::string title, x_label, y_label;
  std::vector<double> x;         // x positions shared by every series (e.g. K = 1..10); finite and increasing
  std::vector<Series> series;
  bool log_y = false;            // then every value that is not NaN must be > 0
};

struct BarChart {
  std::string title, y_label;
  std::vector<std::string> groups;  // category labels along x (e.g. loss names); wrapped or shrunk by fit_label
  std::vector<Series> series;       // one bar per series inside each group
  bool log_y = false;               // bars then rise from the axis bottom; values must be > 0 (or NaN)
};

// CV_8UC3 BGR on white. Throws c3reg::Error for malformed input (sizes, non-positive values on a log axis, an
// empty chart); a chart whose values are all NaN is legal and says "no data".
cv::Mat draw(const LineChart& chart, int width_px = 960, int height_px = 600);
cv::Mat draw(const BarChart& chart, int width_px = 960, int height_px = 600);

// ---- Axes -------------------------------------------------------------------------------------------------------

// Round tick values in steps of 1, 2 or 5 times a power of ten: the smallest such step for which at most
// max_ticks ticks cover [lo, hi] (lo < hi), from a multiple of the step <= lo to one >= hi. max_ticks >= 3, since
// a range around 0 needs -step, 0 and step.
std::vector<double> nice_ticks(double lo, double hi, int max_ticks);
// Ticks of a log axis covering [lo, hi] (0 < lo < hi), first <= lo and last >= hi: 1, 2 and 5 times each power of
// ten when the range spans at most three decades, else powers of ten only (every k-th one, so that there are at
// most 11).
std::vector<double> log_ticks(double lo, double hi);
// What a tick reads as: the fewest decimals that tell apart ticks of this linear step ("0.0", "0.2", ...), or
// printf's %g for a log tick (step = 0).
std::string tick_label(double value, double step);

// Maps values in [lo, hi] onto pixels [px_lo, px_hi]; a y axis has px_lo at the bottom, so px_lo > px_hi.
struct Axis {
  double lo = 0, hi = 1;
  bool log = false;             // log10 spacing; then 0 < lo < hi
  double px_lo = 0, px_hi = 1;  // pixel coordinate of lo and of hi (pixel centres: column or row index)
  // Pixel coordinate of v; values outside [lo, hi] extrapolate; NaN for NaN, and for v <= 0 on a log axis.
  double to_px(double v) const;
};

// ---- Layout (where draw() puts things; exposed for tests) ---------------------------------------------------------

// A legend entry: the swatch's top-left corner; the label follows it.
struct LegendEntry {
  int series = 0;
  cv::Point origin_px;
};

// A group label after fitting: one to three lines at a putText scale.
struct FittedLabel {
  std::vector<std::string> lines;
  double font_scale = 0;
};

struct Layout {
  cv::Rect plot_px;                    // the plot area; the axes run along its left and bottom edges
  Axis x, y;                           // bar chart: x maps group index g to its slot's centre (lo -0.5, hi n-0.5)
  std::vector<double> x_ticks;         // labelled x ticks (line chart; empty for a bar chart)
  std::vector<double> y_ticks;         // labelled y ticks
  double y_step = 0;                   // linear y tick step for tick_label; 0 on a log axis
  double x_step = 0;
  double size_scale = 1;               // 1 at 960 x 600 px; every font, margin and line width scales with it
  double title_font_scale = 0;         // FONT_HERSHEY_DUPLEX; smaller than usual when a long title must fit
  int title_baseline_px = 0;
  std::vector<LegendEntry> legend;
  std::vector<FittedLabel> group_labels;  // bar chart: one per group, all at one font scale
  double bar_width_px = 0;             // bar chart: width of one bar
  int bar_count = 0;                   // bar chart: bars per group (the number of series)
  bool has_data = false;               // false when every value is NaN

  // Bar chart: x pixel of the centre of the bar of `series` in `group`.
  double bar_centre_px(int group, int series) const;
};

// Validates the chart (as draw() does) and lays it out for an image of this size.
Layout layout(const LineChart& chart, int width_px, int height_px);
Layout layout(const BarChart& chart, int width_px, int height_px);

// Fits a category label into max_width_px (FONT_HERSHEY_SIMPLEX, thickness 1): one line at font_scale if it fits;
// else wrapped after '_', '-', '/' or at spaces into at most max_lines lines; else the same at smaller scales down
// to min_font_scale; else, at min_font_scale, a line too wide and the last line kept are cut to end in "..".
FittedLabel fit_label(const std::string& text, int max_width_px, double font_scale, double min_font_scale,
                      int max_lines = 3);

// The colour of series i (BGR): the Okabe-Ito palette, which colour-blind readers can tell apart, in an order that
// puts the strong colours first and leaves yellow (weak on white) for last; it repeats after 8.
cv::Scalar series_colour(size_t i);

}  // namespace c3reg::chart
