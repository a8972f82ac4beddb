// Sizes, fonts and colours that the chart's layout and its drawing must agree on, and the text helpers both use
// (measuring, anchored and rotated text). Internal to chart_*.cpp.
#pragma once

#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace c3reg::chart {

// Everything in pixels or putText scales, for one size_scale (1 at 960 x 600 px).
struct Style {
  double tick_font = 0.5;     // tick labels, legend, group labels (FONT_HERSHEY_SIMPLEX)
  double label_font = 0.6;    // axis labels (FONT_HERSHEY_SIMPLEX)
  double title_font = 0.75;   // title (FONT_HERSHEY_DUPLEX)
  int pad = 14;               // image border to the outermost text
  int gap = 6;                // between a text and what it labels
  int tick_len = 5;
  int marker_radius = 4;
  int line_thickness = 2;     // series lines
  int line_swatch_width = 30; // legend sample of a line with its marker
  int bar_swatch_width = 12;  // legend sample of a bar: a square as tall as the legend text
  int swatch_width(bool bars) const { return bars ? bar_swatch_width : line_swatch_width; }
};
Style style(double size_scale);

constexpr int kTextFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kTitleFont = cv::FONT_HERSHEY_DUPLEX;
// Every text is drawn with thickness 1: fit_label measures at it, and thicker Hershey strokes blot small text.
constexpr int kTextThickness = 1;

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kTextColour(40, 40, 40);
const cv::Scalar kSpineColour(90, 90, 90);
const cv::Scalar kGridColour(225, 225, 225);
const cv::Scalar kMinorGridColour(242, 242, 242);
const cv::Scalar kWhiskerColour(50, 50, 50);  // bar whiskers: in the bar's own colour they would vanish into it

cv::Size text_size(const std::string& text, int font, double scale);
// Height of one line of text (cap height plus descender room), for stacking lines and sizing margins.
int line_height(int font, double scale);

enum class Align { kStart, kCentre, kEnd };
// Draws text with its box placed relative to `at`: horizontally its left edge, centre or right edge at at.x;
// vertically its top, middle or baseline at at.y (kStart = top, kCentre = middle, kEnd = baseline).
void put_text(cv::Mat& image, const std::string& text, cv::Point at, Align horizontal, Align vertical, int font,
              double scale, const cv::Scalar& colour);
// Draws text turned 90 degrees counter-clockwise (reading bottom to top) centred on `centre`, as a y-axis label.
void put_text_upward(cv::Mat& image, const std::string& text, cv::Point centre, int font, double scale,
                     const cv::Scalar& colour);

}  // namespace c3reg::chart
