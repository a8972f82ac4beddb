// Colour previews of rendergt's frames (see the header).
#include "c3reg/report/gt_previews.h"

#include <opencv2/imgproc.hpp>

#include <cmath>

#include "c3reg/chart.h"
#include "c3reg/error.h"
#include "../chart_style.h"

namespace c3reg::report {

namespace {

constexpr double kPi = 3.14159265358979323846;

double round_up(double max_value) {
  if (!(max_value > 0)) return 1;
  return chart::nice_ticks(0, max_value, 6).back();
}

// The HSV colour of flow (du, dv) at full scale max_px, as OpenCV's 8-bit HSV holds it: hue = direction,
// saturation = magnitude, value = 255. Images of it are turned into BGR by one cvtColor.
cv::Vec3b flow_hsv(double du, double dv, double max_px) {
  const double magnitude = std::min(1.0, std::hypot(du, dv) / max_px);
  double angle = std::atan2(dv, du);  // -pi..pi
  if (angle < 0) angle += 2 * kPi;
  return cv::Vec3b(cv::saturate_cast<uint8_t>(angle / (2 * kPi) * 180.0), cv::saturate_cast<uint8_t>(magnitude * 255.0),
                   255);
}

cv::Mat hsv_to_bgr(const cv::Mat& hsv) {
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr;
}

// A black label, the charts' font, horizontally aligned at `at`, whose baseline is at.y.
void put_text(cv::Mat* image, const std::string& text, cv::Point at, double scale,
              chart::Align horizontal = chart::Align::kStart) {
  chart::put_text(*image, text, at, horizontal, chart::Align::kEnd, chart::kTextFont, scale, cv::Scalar(0, 0, 0));
}

void require_type(const cv::Mat& m, int type, const char* what) {
  if (m.empty() || m.type() != type) throw Error(std::string("report: ") + what + " has the wrong image type");
}

}  // namespace

double depth_preview_range_mm(const cv::Mat& depth_mm) {
  require_type(depth_mm, CV_32FC1, "the depth preview's input");
  double max_value = 0;
  for (int v = 0; v < depth_mm.rows; ++v)
    for (int u = 0; u < depth_mm.cols; ++u) {
      const float d = depth_mm.at<float>(v, u);
      if (std::isfinite(d) && d > max_value) max_value = d;
    }
  return round_up(max_value);
}

cv::Mat depth_preview(const cv::Mat& depth_mm, double max_mm) {
  require_type(depth_mm, CV_32FC1, "the depth preview's input");
  cv::Mat grey(depth_mm.size(), CV_8UC1), out;
  for (int v = 0; v < depth_mm.rows; ++v)
    for (int u = 0; u < depth_mm.cols; ++u) {
      const float d = depth_mm.at<float>(v, u);
      grey.at<uint8_t>(v, u) = cv::saturate_cast<uint8_t>(std::isfinite(d) ? d / max_mm * 255.0 : 0);
    }
  cv::applyColorMap(grey, out, cv::COLORMAP_VIRIDIS);
  for (int v = 0; v < depth_mm.rows; ++v)
    for (int u = 0; u < depth_mm.cols; ++u) {
      const float d = depth_mm.at<float>(v, u);
      if (!(std::isfinite(d) && d > 0)) out.at<cv::Vec3b>(v, u) = cv::Vec3b(0, 0, 0);
    }
  return out;
}

cv::Mat depth_scale_bar(double max_mm, int width_px) {
  const int margin = 20, bar_top = 8, bar_height = 18;
  cv::Mat out(80, width_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int bar_width = width_px - 2 * margin;
  cv::Mat ramp(1, bar_width, CV_8UC1), colours;
  for (int u = 0; u < bar_width; ++u) ramp.at<uint8_t>(0, u) = cv::saturate_cast<uint8_t>(u * 255.0 / (bar_width - 1));
  cv::applyColorMap(ramp, colours, cv::COLORMAP_VIRIDIS);
  cv::resize(colours, colours, cv::Size(bar_width, bar_height), 0, 0, cv::INTER_NEAREST);
  colours.copyTo(out(cv::Rect(margin, bar_top, bar_width, bar_height)));
  const std::vector<double> ticks = chart::nice_ticks(0, max_mm, 6);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : max_mm;
  for (double t : ticks) {
    if (t > max_mm + 1e-9) break;
    const int x = margin + static_cast<int>(std::lround(t / max_mm * (bar_width - 1)));
    cv::line(out, cv::Point(x, bar_top + bar_height), cv::Point(x, bar_top + bar_height + 5), cv::Scalar(0, 0, 0));
    put_text(&out, chart::tick_label(t, step), cv::Point(x, bar_top + bar_height + 20), 0.45, chart::Align::kCentre);
  }
  put_text(&out, "depth along the camera's z axis (mm)", cv::Point(width_px / 2, 74), 0.45, chart::Align::kCentre);
  return out;
}

cv::Mat normals_preview(const cv::Mat& normals_xyz, const cv::Mat& has_surface) {
  require_type(normals_xyz, CV_32FC3, "the normals preview's input");
  require_type(has_surface, CV_8UC1, "the normals preview's surface mask");
  cv::Mat out(normals_xyz.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int v = 0; v < out.rows; ++v)
    for (int u = 0; u < out.cols; ++u) {
      if (!has_surface.at<uint8_t>(v, u)) continue;
      const cv::Vec3f n = normals_xyz.at<cv::Vec3f>(v, u);
      auto code = [](float c) { return cv::saturate_cast<uint8_t>((c + 1.0) * 0.5 * 255.0); };
      out.at<cv::Vec3b>(v, u) = cv::Vec3b(code(n[2]), code(n[1]), code(n[0]));  // BGR = z, y, x
    }
  return out;
}

double flow_preview_range_px(const cv::Mat& flow_px) {
  require_type(flow_px, CV_32FC2, "the flow preview's input");
  double max_value = 0;
  for (int v = 0; v < flow_px.rows; ++v)
    for (int u = 0; u < flow_px.cols; ++u) {
      const cv::Vec2f f = flow_px.at<cv::Vec2f>(v, u);
      const double m = std::hypot(f[0], f[1]);
      if (std::isfinite(m) && m > max_value) max_value = m;
    }
  return round_up(max_value);
}

cv::Mat flow_preview(const cv::Mat& flow_px, double max_px) {
  require_type(flow_px, CV_32FC2, "the flow preview's input");
  cv::Mat hsv(flow_px.size(), CV_8UC3, cv::Scalar(0, 0, 0));  // value 0: black where there is no flow
  for (int v = 0; v < hsv.rows; ++v)
    for (int u = 0; u < hsv.cols; ++u) {
      const cv::Vec2f f = flow_px.at<cv::Vec2f>(v, u);
      if (std::isfinite(f[0]) && std::isfinite(f[1])) hsv.at<cv::Vec3b>(v, u) = flow_hsv(f[0], f[1], max_px);
    }
  return hsv_to_bgr(hsv);
}

cv::Mat flow_wheel(double max_px, int size_px) {
  cv::Mat hsv(size_px, size_px, CV_8UC3, cv::Scalar(0, 0, 255));  // saturation 0, value 255: white
  const int margin = 36;
  const double radius = (size_px - 2 * margin) / 2.0, centre = size_px / 2.0;
  for (int v = 0; v < size_px; ++v)
    for (int u = 0; u < size_px; ++u) {
      const double du = (u - centre) / radius * max_px, dv = (v - centre) / radius * max_px;
      if (std::hypot(du, dv) <= max_px) hsv.at<cv::Vec3b>(v, u) = flow_hsv(du, dv, max_px);
    }
  cv::Mat out = hsv_to_bgr(hsv);
  // Axes through the centre, labelled in px: du to the right, dv down (image rows grow downwards).
  const cv::Scalar black(0, 0, 0);
  const int c = static_cast<int>(centre), lo = margin - 6, hi = size_px - margin + 6;
  cv::line(out, cv::Point(lo, c), cv::Point(hi, c), black);
  cv::line(out, cv::Point(c, lo), cv::Point(c, hi), black);
  const std::string m = chart::tick_label(max_px, max_px);
  put_text(&out, "-" + m, cv::Point(margin, c - 6), 0.4, chart::Align::kCentre);
  put_text(&out, "+" + m, cv::Point(size_px - margin, c - 6), 0.4, chart::Align::kCentre);
  put_text(&out, "du (px)", cv::Point(size_px - 4, c + 18), 0.4, chart::Align::kEnd);
  put_text(&out, "-" + m, cv::Point(c + 4, margin - 10), 0.4);
  put_text(&out, "+" + m + "  dv (px)", cv::Point(c + 4, size_px - margin + 22), 0.4);
  return out;
}

cv::Mat occlusion_preview(const cv::Mat& diffuse, const cv::Mat& occlusion) {
  require_type(diffuse, CV_8UC1, "the occlusion preview's shading");
  require_type(occlusion, CV_8UC1, "the occlusion preview's input");
  if (diffuse.size() != occlusion.size()) throw Error("report: the shading and the occlusion differ in size");
  cv::Mat out;
  cv::cvtColor(diffuse * 0.6, out, cv::COLOR_GRAY2BGR);
  out.setTo(cv::Scalar(0, 0, 255), occlusion);
  return out;
}

}  // namespace c3reg::report
