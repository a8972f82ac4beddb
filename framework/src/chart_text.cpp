// Chart text: sizes for a scale, measuring and placing Hershey text, upward y labels, and fitting group labels.
#include <algorithm>
#include <cmath>

#include "c3reg/chart.h"
#include "chart_style.h"

namespace c3reg::chart {
namespace {

int scaled_px(double px, double size_scale) { return std::max(1, static_cast<int>(std::lround(px * size_scale))); }

// The label cut into pieces that may end a line: each piece keeps its trailing '_', '-', '/' or space.
std::vector<std::string> break_pieces(const std::string& text) {
  std::vector<std::string> pieces(1);
  for (const char c : text) {
    pieces.back() += c;
    if (c == '_' || c == '-' || c == '/' || c == ' ') pieces.emplace_back();
  }
  if (pieces.back().empty()) pieces.pop_back();
  return pieces;
}

// A space that ends a line is not drawn, so it must not count against the width either.
std::string trim_right(std::string s) {
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

int width(const std::string& s, double scale) { return text_size(s, kTextFont, scale).width; }

// Greedy wrapping: each line takes pieces while it fits (a single piece too wide still makes its own line).
std::vector<std::string> wrap(const std::string& text, int max_width_px, double scale) {
  std::vector<std::string> lines;
  std::string line;
  for (const std::string& piece : break_pieces(text)) {
    if (!line.empty() && width(trim_right(line + piece), scale) > max_width_px) {
      lines.push_back(trim_right(line));
      line.clear();
    }
    line += piece;
  }
  if (!line.empty() || lines.empty()) lines.push_back(trim_right(line));
  return lines;
}

// The longest start of s that, followed by "..", fits; just ".." when nothing does.
std::string cut_to_fit(const std::string& s, int max_width_px, double scale) {
  for (size_t n = s.size(); n > 0; --n) {
    const std::string cut = trim_right(s.substr(0, n)) + "..";
    if (width(cut, scale) <= max_width_px) return cut;
  }
  return "..";
}

}  // namespace

Style style(double size_scale) {
  const double s = size_scale;
  // Hershey text below scale ~0.38 turns to smudges, so fonts shrink less than the image; margins are measured
  // from the text and follow.
  const double f = std::max(s, 0.75);
  Style st;
  st.tick_font = 0.5 * f;
  st.label_font = 0.6 * f;
  st.title_font = 0.75 * f;
  st.pad = scaled_px(14, s);
  st.gap = scaled_px(6, s);
  st.tick_len = scaled_px(5, s);
  st.marker_radius = scaled_px(4, s);
  st.line_thickness = scaled_px(2, s);
  st.line_swatch_width = scaled_px(30, f);
  st.bar_swatch_width = text_size("A", kTextFont, st.tick_font).height + scaled_px(4, f);
  return st;
}

cv::Size text_size(const std::string& text, int font, double scale) {
  int baseline = 0;
  return cv::getTextSize(text, font, scale, kTextThickness, &baseline);
}

int line_height(int font, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize("Ag", font, scale, kTextThickness, &baseline);
  return size.height + baseline + 1;
}

void put_text(cv::Mat& image, const std::string& text, cv::Point at, Align horizontal, Align vertical, int font,
              double scale, const cv::Scalar& colour) {
  const cv::Size size = text_size(text, font, scale);
  cv::Point origin = at;  // putText's origin is the left end of the baseline
  if (horizontal == Align::kCentre) origin.x -= size.width / 2;
  if (horizontal == Align::kEnd) origin.x -= size.width;
  if (vertical == Align::kStart) origin.y += size.height;
  if (vertical == Align::kCentre) origin.y += size.height / 2;
  cv::putText(image, text, origin, font, scale, colour, kTextThickness, cv::LINE_AA);
}

void put_text_upward(cv::Mat& image, const std::string& text, cv::Point centre, int font, double scale,
                     const cv::Scalar& colour) {
  // putText cannot turn text, so draw it level on a white patch, turn the patch, and darken the image with it
  // (min): whatever was already drawn under the patch's white margin survives.
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, font, scale, kTextThickness, &baseline);
  const int margin = 2;
  cv::Mat level(size.height + baseline + 2 * margin, size.width + 2 * margin, CV_8UC3, kWhite);
  cv::putText(level, text, cv::Point(margin, margin + size.height), font, scale, colour, kTextThickness, cv::LINE_AA);
  cv::Mat upward;
  cv::rotate(level, upward, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect where(centre.x - upward.cols / 2, centre.y - upward.rows / 2, upward.cols, upward.rows);
  const cv::Rect visible = where & cv::Rect(0, 0, image.cols, image.rows);
  if (visible.empty()) return;
  cv::Mat target = image(visible);
  cv::min(target, upward(visible - where.tl()), target);
}

FittedLabel fit_label(const std::string& text, int max_width_px, double font_scale, double min_font_scale,
                      int max_lines) {
  max_lines = std::max(1, max_lines);
  min_font_scale = std::min(min_font_scale, font_scale);
  const auto fits = [&](const std::vector<std::string>& lines, double scale) {
    if (static_cast<int>(lines.size()) > max_lines) return false;
    for (const std::string& line : lines)
      if (width(line, scale) > max_width_px) return false;
    return true;
  };
  // Shrink in 10 % steps: wrapping at a readable size beats one line of tiny text, so every size wraps first.
  for (double scale = font_scale; scale > min_font_scale * 1.0001; scale *= 0.9) {
    std::vector<std::string> lines = wrap(text, max_width_px, scale);
    if (fits(lines, scale)) return {lines, scale};
  }
  std::vector<std::string> lines = wrap(text, max_width_px, min_font_scale);
  const bool dropped = static_cast<int>(lines.size()) > max_lines;
  if (dropped) lines.resize(max_lines);
  for (size_t i = 0; i < lines.size(); ++i) {
    const bool last = i + 1 == lines.size();
    if (width(lines[i], min_font_scale) > max_width_px || (last && dropped))
      lines[i] = cut_to_fit(last && dropped ? lines[i] + " " : lines[i], max_width_px, min_font_scale);
  }
  return {lines, min_font_scale};
}

}  // namespace c3reg::chart
