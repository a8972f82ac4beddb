// Charts for sweep results: 1-2-5 and log ticks of known ranges, value -> pixel mapping, bars and line points found
// in the image where the layout says they are, NaN left undrawn, label fitting, and malformed charts refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

#include "c3reg/chart.h"
#include "c3reg/error.h"

using Catch::Matchers::Contains;
using namespace c3reg::chart;

namespace {

const double kNaN = std::nan("");

bool is_colour(const cv::Vec3b& pixel, const cv::Scalar& colour, int tolerance) {
  for (int c = 0; c < 3; ++c)
    if (std::abs(pixel[c] - static_cast<int>(colour[c])) > tolerance) return false;
  return true;
}

// Pixels within `radius` of (x, y) that have (nearly) this colour.
int colour_pixels_near(const cv::Mat& image, double x, double y, int radius, const cv::Scalar& colour,
                       int tolerance = 30) {
  int count = 0;
  const int cx = static_cast<int>(std::lround(x)), cy = static_cast<int>(std::lround(y));
  for (int v = cy - radius; v <= cy + radius; ++v)
    for (int u = cx - radius; u <= cx + radius; ++u)
      if (u >= 0 && v >= 0 && u < image.cols && v < image.rows &&
          is_colour(image.at<cv::Vec3b>(v, u), colour, tolerance))
        ++count;
  return count;
}

int colour_pixels(const cv::Mat& image, const cv::Scalar& colour, int tolerance = 30) {
  return colour_pixels_near(image, image.cols / 2.0, image.rows / 2.0, std::max(image.cols, image.rows), colour,
                            tolerance);
}

Series series(const std::string& label, std::vector<double> y) {
  Series s;
  s.label = label;
  s.y = std::move(y);
  return s;
}

LineChart line_chart(std::vector<double> x, std::vector<Series> s, bool log_y = false) {
  LineChart c;
  c.title = "rotation error";
  c.x_label = "keyframes K";
  c.y_label = "error (deg)";
  c.x = std::move(x);
  c.series = std::move(s);
  c.log_y = log_y;
  return c;
}

BarChart bar_chart(std::vector<std::string> groups, std::vector<Series> s, bool log_y = false) {
  BarChart c;
  c.title = "per loss";
  c.y_label = "error (mm)";
  c.groups = std::move(groups);
  c.series = std::move(s);
  c.log_y = log_y;
  return c;
}

// Whether `step` is 1, 2 or 5 times a power of ten.
bool is_125_step(double step) {
  const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  return std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 || std::abs(mantissa - 5) < 1e-6;
}

int text_width(const std::string& text, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
}

}  // namespace

TEST_CASE("chart ticks: 1-2-5 steps of known ranges", "[chart]") {
  const std::vector<double> a = nice_ticks(0, 0.93, 6);
  REQUIRE(a.size() == 6);
  for (int i = 0; i < 6; ++i) CHECK(a[i] == Approx(0.2 * i).margin(1e-12));
  CHECK(a[3] == 0.6);  // the decimal value itself, not 3 * 0.2 = 0.6000000000000001

  const std::vector<double> b = nice_ticks(0.13, 0.71, 6);  // 0.1 steps would need 8 ticks
  REQUIRE(b.size() == 5);
  for (int i = 0; i < 5; ++i) CHECK(b[i] == Approx(0.2 * i).margin(1e-12));

  const std::vector<double> c = nice_ticks(-3.7, 12.2, 8);  // 2s would need 10 (-4..14)
  CHECK(c == std::vector<double>{-5, 0, 5, 10, 15});

  CHECK(nice_ticks(1, 10, 10) == std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  CHECK(nice_ticks(0, 4e6, 5) == std::vector<double>{0, 1e6, 2e6, 3e6, 4e6});
}

TEST_CASE("chart ticks: random ranges get the finest 1-2-5 step that covers them", "[chart]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-4, 4), unit(0, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    const double scale = std::pow(10.0, exponent(rng));
    const double lo = (unit(rng) - 0.5) * scale, hi = lo + (0.01 + unit(rng)) * scale;
    const int max_ticks = 3 + static_cast<int>(unit(rng) * 9);
    const std::vector<double> t = nice_ticks(lo, hi, max_ticks);
    INFO("[" << lo << ", " << hi << "] max " << max_ticks);
    REQUIRE(t.size() >= 2);
    CHECK(static_cast<int>(t.size()) <= max_ticks);
    CHECK(t.front() <= lo + 1e-9 * scale);
    CHECK(t.back() >= hi - 1e-9 * scale);
    const double step = t[1] - t[0];
    CHECK(is_125_step(step));
    CHECK(std::abs(t.front() / step - std::round(t.front() / step)) < 1e-6);  // ticks are multiples of the step
    // The next finer 1-2-5 step would have needed more ticks.
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double finer = step * (std::abs(mantissa - 2) < 1e-6 ? 0.5 : std::abs(mantissa - 5) < 1e-6 ? 0.4 : 0.5);
    const double finer_count = std::ceil(hi / finer - 1e-9) - std::floor(lo / finer + 1e-9) + 1;
    CHECK(finer_count > max_ticks);
  }
}

TEST_CASE("chart ticks: log ticks are decades, with 2 and 5 between few of them", "[chart]") {
  // [0.12, 15] spans 3 decades (0.1 .. 100): 1-2-5 ticks from the last <= 0.12 to the first >= 15.
  CHECK(log_ticks(0.12, 15) == std::vector<double>{0.1, 0.2, 0.5, 1, 2, 5, 10, 20});
  CHECK(log_ticks(0.1, 10) == std::vector<double>{0.1, 0.2, 0.5, 1, 2, 5, 10});
  CHECK(log_ticks(2.5, 4) == std::vector<double>{2, 5});
  CHECK(log_ticks(0.0012, 15) == std::vector<double>{0.001, 0.01, 0.1, 1, 10, 100});  // 5 decades: powers only
  // 12 decades would be 13 ticks: every second power of ten.
  CHECK(log_ticks(1e-6, 1e6) == std::vector<double>{1e-6, 1e-4, 1e-2, 1, 1e2, 1e4, 1e6});
}

TEST_CASE("chart ticks: labels show the decimals their step needs", "[chart]") {
  CHECK(tick_label(0, 0.2) == "0.0");
  CHECK(tick_label(3 * 0.2, 0.2) == "0.6");
  CHECK(tick_label(0.05, 0.05) == "0.05");
  CHECK(tick_label(20, 5) == "20");
  CHECK(tick_label(-5, 5) == "-5");
  CHECK(tick_label(0.001, 0) == "0.001");  // log ticks
  CHECK(tick_label(100, 0) == "100");
}

TEST_CASE("chart axis: linear and log mapping of values to pixels", "[chart]") {
  const Axis x{2, 12, false, 100, 600};
  CHECK(x.to_px(2) == Approx(100));
  CHECK(x.to_px(12) == Approx(600));
  CHECK(x.to_px(7) == Approx(350));
  const Axis y{0, 5, false, 500, 50};  // rows grow downwards: larger values map to smaller rows
  double previous = y.to_px(0);
  for (double v = 0.1; v <= 5; v += 0.1) {
    CHECK(y.to_px(v) < previous);
    previous = y.to_px(v);
  }
  const Axis log_y{0.1, 10, true, 500, 100};
  CHECK(log_y.to_px(0.1) == Approx(500));
  CHECK(log_y.to_px(10) == Approx(100));
  CHECK(log_y.to_px(1) == Approx(300));  // midway: one decade either side
  CHECK(log_y.to_px(std::sqrt(10.0)) == Approx(200));
  CHECK(std::isnan(log_y.to_px(0)));
  CHECK(std::isnan(log_y.to_px(-1)));
  CHECK(std::isnan(x.to_px(kNaN)));
}

TEST_CASE("chart bars: a bar's top edge is where the y axis maps its value", "[chart]") {
  for (const double v : {0.37, 3.7, 8.0}) {
    const BarChart chart = bar_chart({"depth_ncc"}, {series("rotation", {v})});
    const Layout L = layout(chart, 960, 600);
    CHECK(L.y.lo == 0);  // a linear bar axis starts at 0
    CHECK(L.y.hi >= v);
    const cv::Mat image = draw(chart, 960, 600);
    REQUIRE(image.type() == CV_8UC3);
    REQUIRE(image.size() == cv::Size(960, 600));
    // One bar in one group sits in the middle of the plot.
    const double centre = L.bar_centre_px(0, 0);
    CHECK(std::abs(centre - (L.plot_px.x + L.plot_px.width / 2.0)) <= 1);
    const int column = static_cast<int>(std::lround(centre));
    int top = -1, bottom = -1;
    for (int row = L.plot_px.y; row < image.rows; ++row)  // from the plot's top: the legend swatch is above
      if (is_colour(image.at<cv::Vec3b>(row, column), series_colour(0), 0)) {
        if (top < 0) top = row;
        bottom = row;
      }
    INFO("v = " << v);
    REQUIRE(top >= 0);
    CHECK(std::abs(top - L.y.to_px(v)) <= 2);
    CHECK(std::abs(bottom - L.y.to_px(0)) <= 2);
  }
}

TEST_CASE("chart bars: the y range covers the whiskers and they are drawn at the quartiles", "[chart]") {
  Series s = series("translation", {2, 3});
  s.y_low = {1.5, 2.0};
  s.y_high = {2.6, 7.4};
  const BarChart chart = bar_chart({"depth_l1", "edge_dice"}, {s});
  const Layout L = layout(chart, 960, 600);
  CHECK(L.y.lo == 0);
  CHECK(L.y.hi >= 7.4);
  const cv::Mat image = draw(chart, 960, 600);
  // Dark whisker pixels at the top of the second group's whisker, none well above it.
  const double x = L.bar_centre_px(1, 0);
  const cv::Scalar dark(50, 50, 50);
  CHECK(colour_pixels_near(image, x, L.y.to_px(7.4), 2, dark, 60) > 0);
  CHECK(colour_pixels_near(image, x, L.y.to_px(7.4) - 12, 3, dark, 60) == 0);
}

TEST_CASE("chart bars: several series share a group side by side, in their own colours", "[chart]") {
  const BarChart chart = bar_chart({"a", "b", "c"}, {series("depth", {1, 2, 3}), series("colour", {2, 3, 4})});
  const Layout L = layout(chart, 960, 600);
  const cv::Mat image = draw(chart, 960, 600);
  for (int g = 0; g < 3; ++g) {
    CHECK(L.bar_centre_px(g, 0) < L.x.to_px(g));
    CHECK(L.bar_centre_px(g, 1) > L.x.to_px(g));
    for (int k = 0; k < 2; ++k) {
      const double row = (L.y.to_px(0) + L.y.to_px(chart.series[k].y[g])) / 2;  // halfway up the bar
      CHECK(colour_pixels_near(image, L.bar_centre_px(g, k), row, 0, series_colour(k), 0) == 1);
    }
  }
}

TEST_CASE("chart lines: each point is drawn in its series' colour where the axes map it", "[chart]") {
  const LineChart chart = line_chart({1, 2, 3, 4, 5}, {series("depth_ncc", {0.5, 1.7, 1.1, 2.9, 2.2})});
  const Layout L = layout(chart, 960, 600);
  const cv::Mat image = draw(chart, 960, 600);
  for (size_t i = 0; i < chart.x.size(); ++i) {
    INFO("point " << i);
    const double x = L.x.to_px(chart.x[i]), y = L.y.to_px(chart.series[0].y[i]);
    CHECK(L.plot_px.contains(cv::Point(static_cast<int>(x), static_cast<int>(y))));
    CHECK(colour_pixels_near(image, x, y, 1, series_colour(0), 10) >= 5);  // the marker's solid middle
  }
  // Far from the line (top left of the plot, where no value is), the series colour does not appear.
  CHECK(colour_pixels_near(image, L.x.to_px(1.5), L.y.to_px(2.9), 8, series_colour(0)) == 0);
}

TEST_CASE("chart lines: on a log axis, 1 lies midway between 0.1 and 10", "[chart]") {
  const LineChart chart = line_chart({1, 2, 3}, {series("edge_dice", {0.1, 1, 10})}, true);
  const Layout L = layout(chart, 960, 600);
  CHECK(L.y.lo == Approx(0.1));
  CHECK(L.y.hi == Approx(10));
  CHECK(L.y.to_px(1) == Approx((L.y.to_px(0.1) + L.y.to_px(10)) / 2));
  const cv::Mat image = draw(chart, 960, 600);
  const int middle_row = static_cast<int>(std::lround((L.y.px_lo + L.y.px_hi) / 2));
  CHECK(colour_pixels_near(image, L.x.to_px(2), middle_row, 1, series_colour(0), 10) >= 5);
}

TEST_CASE("chart NaN: a missing value is not drawn, neither as 0 nor joined across", "[chart]") {
  const LineChart chart = line_chart({1, 2, 3}, {series("depth_l1", {2, kNaN, 4})});
  const Layout L = layout(chart, 960, 600);
  CHECK(L.y.lo > 0);  // the NaN did not pull the range down to 0
  const cv::Mat image = draw(chart, 960, 600);
  CHECK(colour_pixels_near(image, L.x.to_px(1), L.y.to_px(2), 1, series_colour(0), 10) >= 5);
  CHECK(colour_pixels_near(image, L.x.to_px(3), L.y.to_px(4), 1, series_colour(0), 10) >= 5);
  // Where a line from the first to the last point would pass, and at the axis bottom (where a 0 would be drawn,
  // clamped), there is nothing.
  CHECK(colour_pixels_near(image, L.x.to_px(2), L.y.to_px(3), 6, series_colour(0)) == 0);
  CHECK(colour_pixels_near(image, L.x.to_px(2), L.y.px_lo, 6, series_colour(0)) == 0);

  const BarChart bars = bar_chart({"a", "b"}, {series("depth", {kNaN, 3})});
  const Layout B = layout(bars, 960, 600);
  const cv::Mat bar_image = draw(bars, 960, 600);
  CHECK(colour_pixels_near(bar_image, B.x.to_px(0), (B.y.px_lo + B.y.px_hi) / 2, 20, series_colour(0)) == 0);
  CHECK(colour_pixels_near(bar_image, B.x.to_px(1), B.y.to_px(1.5), 0, series_colour(0), 0) == 1);
}

TEST_CASE("chart NaN: a chart of only NaN draws its axes and no data", "[chart]") {
  Series s = series("depth", {kNaN, kNaN});
  s.y_low = {kNaN, kNaN};
  s.y_high = {kNaN, kNaN};
  for (const bool log_y : {false, true}) {
    const LineChart chart = line_chart({1, 2}, {s}, log_y);
    const Layout L = layout(chart, 960, 600);
    CHECK_FALSE(L.has_data);
    CHECK(L.y_ticks.size() >= 2);
    const cv::Mat image = draw(chart, 960, 600);
    // Only the legend swatch carries the series colour; the plot area has none of it, but has axes and text.
    cv::Mat plot = image(L.plot_px);
    CHECK(colour_pixels(plot, series_colour(0)) == 0);
    CHECK(cv::countNonZero(image.reshape(1) < 128) > 0);
    const Layout B = layout(bar_chart({"a", "b"}, {s}, log_y), 960, 600);
    CHECK_FALSE(B.has_data);
  }
}

TEST_CASE("chart legend: labelled series get an entry, in order, below the title", "[chart]") {
  const LineChart chart =
      line_chart({1, 2}, {series("depth_ncc", {1, 2}), series("", {2, 3}), series("edge_dice", {3, 1})});
  const Layout L = layout(chart, 960, 600);
  REQUIRE(L.legend.size() == 2);
  CHECK(L.legend[0].series == 0);
  CHECK(L.legend[1].series == 2);
  CHECK(L.legend[0].origin_px.x < L.legend[1].origin_px.x);
  CHECK(L.legend[0].origin_px.y > L.title_baseline_px);
  CHECK(L.legend[0].origin_px.y < L.plot_px.y);
}

TEST_CASE("chart labels: long group labels wrap at '_' or shrink, and always fit", "[chart]") {
  const FittedLabel short_label = fit_label("depth_l1", 200, 0.55, 0.33);
  CHECK(short_label.lines == std::vector<std::string>{"depth_l1"});
  CHECK(short_label.font_scale == 0.55);

  const int narrow = text_width("correlation", 0.55) + 2;
  const FittedLabel wrapped = fit_label("gradient_correlation", narrow, 0.55, 0.33);
  CHECK(wrapped.lines == std::vector<std::string>{"gradient_", "correlation"});
  CHECK(wrapped.font_scale == 0.55);

  const FittedLabel spaced = fit_label("mutual information", text_width("information", 0.55), 0.55, 0.33);
  CHECK(spaced.lines == std::vector<std::string>{"mutual", "information"});  // the space does not start a line

  // Three pieces, of which no two fit one line at full size, into two lines: only a smaller font makes it fit.
  const int room = text_width("word_word", 0.55) - 1;
  const FittedLabel shrunk = fit_label("word_word_word", room, 0.55, 0.2, 2);
  CHECK(shrunk.font_scale < 0.55);
  CHECK(shrunk.font_scale > 0.4);  // 10 % steps: not smaller than needed
  CHECK(shrunk.lines.size() == 2);
  for (const std::string& line : shrunk.lines) CHECK(text_width(line, shrunk.font_scale) <= room);

  // Nothing fits at the smallest scale: lines are cut to end in "..".
  const FittedLabel cut = fit_label("normalized_cross_correlation_of_gradients", 40, 0.55, 0.5, 2);
  REQUIRE(cut.lines.size() == 2);
  CHECK(cut.font_scale == 0.5);
  CHECK(cut.lines.back().substr(cut.lines.back().size() - 2) == "..");
  for (const std::string& line : cut.lines) CHECK(text_width(line, 0.5) <= 40);
}

TEST_CASE("chart labels: a bar chart's group labels share one scale and fit their slots", "[chart]") {
  const BarChart chart = bar_chart({"depth_l1", "depth_normalized_cross_correlation", "edge_dice",
                                    "gradient_correlation", "edge_product_weighted", "mutual information", "x"},
                                   {series("rotation", {1, 2, 3, 4, 5, 6, 7})});
  const Layout L = layout(chart, 960, 600);
  REQUIRE(L.group_labels.size() == chart.groups.size());
  const double slot = static_cast<double>(L.plot_px.width) / chart.groups.size();
  for (const FittedLabel& label : L.group_labels) {
    CHECK(label.font_scale == L.group_labels[0].font_scale);
    CHECK(label.lines.size() <= 3);
    for (const std::string& line : label.lines) CHECK(text_width(line, label.font_scale) <= slot);
    // The margin below the plot holds every line.
    int baseline = 0;
    const int line_px = cv::getTextSize("Ag", cv::FONT_HERSHEY_SIMPLEX, label.font_scale, 1, &baseline).height;
    CHECK(L.plot_px.br().y + static_cast<int>(label.lines.size()) * (line_px + baseline) < 600);
  }
}

TEST_CASE("chart palette: eight distinct Okabe-Ito colours, then repeats", "[chart]") {
  for (size_t i = 0; i < 8; ++i)
    for (size_t j = i + 1; j < 8; ++j) CHECK(series_colour(i) != series_colour(j));
  CHECK(series_colour(0) == cv::Scalar(178, 114, 0));  // Okabe-Ito blue (RGB 0, 114, 178)
  CHECK(series_colour(8) == series_colour(0));
}

TEST_CASE("chart: malformed charts are refused with what and where", "[chart][bad_input]") {
  CHECK_THROWS_WITH(draw(line_chart({1, 2, 3}, {series("depth_ncc", {1, 2})})),
                    Contains("series 0 (\"depth_ncc\") has 2 values, but there are 3 x positions"));
  Series lopsided = series("edge_dice", {1, 2, 3});
  lopsided.y_low = {0.5, 1.5, 2.5};
  lopsided.y_high = {2, 3};
  CHECK_THROWS_WITH(draw(line_chart({1, 2, 3}, {series("a", {1, 2, 3}), lopsided})),
                    Contains("series 1 (\"edge_dice\"): y_high has 2 values, but y has 3"));
  CHECK_THROWS_WITH(draw(line_chart({1, 2, 3}, {series("depth_l1", {1, 0, 3})}, true)),
                    Contains("series 0 (\"depth_l1\"): y[1] = 0: a log y axis needs values > 0"));
  Series low_zero = series("q", {1, 2});
  low_zero.y_low = {0.5, -1};
  CHECK_THROWS_WITH(draw(bar_chart({"a", "b"}, {low_zero}, true)), Contains("y_low[1] = -1"));
  CHECK_THROWS_WITH(draw(line_chart({1, 2}, {series("inf", {1, INFINITY})})), Contains("y[1] is infinite"));
  CHECK_THROWS_WITH(draw(line_chart({1, 3, 2}, {series("a", {1, 2, 3})})), Contains("x positions must increase"));
  CHECK_THROWS_WITH(draw(line_chart({}, {})), Contains("chart \"rotation error\": has no x positions"));
  CHECK_THROWS_WITH(draw(line_chart({1, 2}, {})), Contains("has no series"));
  CHECK_THROWS_WITH(draw(bar_chart({}, {series("a", {})})), Contains("has no groups"));
  CHECK_THROWS_WITH(draw(bar_chart({"a", "b"}, {series("a", {1})})), Contains("there are 2 groups"));
  CHECK_THROWS_WITH(draw(bar_chart({"a"}, {series("a", {1})}), 100, 50), Contains("100 x 50 px is too small"));
  CHECK_THROWS_AS(nice_ticks(1, 1, 5), c3reg::Error);
  CHECK_THROWS_WITH(nice_ticks(-1, 1, 2), Contains("max_ticks = 2: must be >= 3"));
  CHECK_THROWS_AS(log_ticks(0, 10), c3reg::Error);
}

TEST_CASE("chart: other image sizes keep the plot inside and the background white", "[chart]") {
  for (const cv::Size size : {cv::Size(480, 300), cv::Size(1920, 1200), cv::Size(1200, 400)}) {
    const BarChart chart = bar_chart({"depth_ncc", "gradient_correlation"}, {series("a", {1, 2})});
    const Layout L = layout(chart, size.width, size.height);
    INFO(size);
    CHECK((L.plot_px & cv::Rect(0, 0, size.width, size.height)) == L.plot_px);
    CHECK(L.plot_px.width > size.width / 2);
    CHECK(L.plot_px.height > size.height / 3);
    const cv::Mat image = draw(chart, size.width, size.height);
    CHECK(image.size() == size);
    CHECK(image.at<cv::Vec3b>(0, 0) == cv::Vec3b(255, 255, 255));
    CHECK(image.at<cv::Vec3b>(size.height - 1, size.width - 1) == cv::Vec3b(255, 255, 255));
  }
}

TEST_CASE("chart lines: whole x values (counts such as K) get whole ticks", "[chart]") {
  Series s;
  s.y = {1.0, 0.6, 0.5};
  const Layout whole = layout(line_chart({1, 3, 5}, {s}), 960, 600);
  REQUIRE(whole.x_ticks.size() >= 2);
  for (double t : whole.x_ticks) CHECK(t == std::round(t));
  CHECK(whole.x_step == 1);
  CHECK(whole.x_ticks.front() <= 1);
  CHECK(whole.x_ticks.back() >= 5);
  // Fractional x keeps the 1-2-5 ticks between whole numbers.
  const Layout fractional = layout(line_chart({1, 1.5, 2}, {s}), 960, 600);
  CHECK(fractional.x_step < 1);
}
