// `c3reg align CONFIG`: the manual alignment of the initial model transform T_initial (the paper's custom GUI,
// the authors' AlignmentModule): the first keyframe overlaid with the mesh rendered at its camera pose while the
// six modelTransform values are moved by trackbars or keys; Enter saves them into the config. --overlay writes the
// same picture without a window; --keys feeds a scripted key sequence to the window's key handler.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <opencv2/highgui.hpp>
#include <sstream>

#include "c3reg/error.h"
#include "c3reg/image_io.h"
#include "c3reg/recording/alignment_overlay.h"
#include "c3reg/recording/sequence_config.h"
#include "commands.h"
#include "common_flags.h"

namespace c3reg_app {

namespace {

using c3reg::TransformParams;
using Clock = std::chrono::steady_clock;

constexpr const char* kParamNames[6] = {"alpha", "beta", "gamma", "tx", "ty", "tz"};
constexpr const char* kWindow = "c3reg align";
// Trackbars are integers: angles in mrad, translations in 0.1 mm.
constexpr double kTrackbarUnit[6] = {1e-3, 1e-3, 1e-3, 0.1, 0.1, 0.1};
constexpr double kDefaultRotationStepRad = 0.005, kDefaultTranslationStepMm = 0.5;

// "a,b,c,x,y,z": X-Y-Z Euler angles in rad, translation in mm (C3VD's modelTransform).
TransformParams parse_transform_text(const std::string& text) {
  std::vector<std::string> fields;
  std::stringstream in(text);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  if (!text.empty() && text.back() == ',') fields.push_back("");
  const std::string expected = "expected 6 comma-separated numbers (alpha,beta,gamma in rad, tx,ty,tz in mm)";
  if (fields.size() != 6)
    c3reg::fail("--transform '" + text + "': " + expected + ", got " + std::to_string(fields.size()));
  TransformParams params;
  for (int i = 0; i < 6; ++i) {
    const char* begin = fields[i].c_str();
    char* end = nullptr;
    params[i] = std::strtod(begin, &end);
    while (end && *end == ' ') ++end;
    if (end == begin || *end != '\0' || !std::isfinite(params[i]))
      c3reg::fail("--transform '" + text + "': value " + std::to_string(i + 1) + " (" + kParamNames[i] + ") '" +
                  fields[i] + "' is not a number; " + expected);
  }
  return params;
}

std::string params_text(const TransformParams& p) {
  std::string out;
  for (int i = 0; i < 6; ++i) out += (i ? "," : "") + c3reg::number_text(p[i], 10);
  return out;
}

double milliseconds_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

struct Args {
  std::string config, mode = "edges", overlay, transform, keys;
  ConfigFlags flags;
  int frame = -1, keyframe = -1;
  double scale = 0.5, opacity = 0.5;
  bool target_edges = false;
};

// What the window shows and the keys change.
struct Session {
  TransformParams start, params;        // the config's (or --transform's) T_initial, and the current one
  TransformParams half_range;           // trackbar range: the registration's bounds about `start`
  double rotation_step_rad = kDefaultRotationStepRad, translation_step_mm = kDefaultTranslationStepMm;
  int frame = 0;
  c3reg::OverlayOptions options;
};

enum class KeyAction { None, Redraw, Save, Quit };

void print_help(const Session& s) {
  std::cout << "c3reg align keys (with the window focused; X-Y-Z Euler angles in rad, R = Rz*Ry*Rx; translation in mm):\n"
               "  q/a alpha +/-   w/s beta +/-   e/d gamma +/-\n"
               "  r/f tx +/-      t/g ty +/-     y/h tz +/-\n"
               "  + or =  double the steps   -  halve them   (now "
            << c3reg::number_text(s.rotation_step_rad) << " rad, " << c3reg::number_text(s.translation_step_mm)
            << " mm)\n"
               "  ] / [   next / previous keyframe    n / p   next / previous frame\n"
               "  m  mode (edges, shading)   o  target depth edges on/off (edges mode)   z  back to the start transform\n"
               "  Enter or S  save as sequence.initial_transform in the config and quit\n"
               "  Esc or x    quit without saving\n"
               "  ? or H      this help\n"
               "Trackbars: each parameter's change from the start transform (angles in mrad, translations in 0.1 mm),\n"
               "over the registration's bounds; the frame; the shading opacity in %.\n"
            << std::flush;
}

void print_transform(const Session& s) {
  std::cout << "transform " << params_text(s.params) << "   (change " << params_text(s.params - s.start) << ")\n"
            << std::flush;
}

KeyAction handle_key(int key, const c3reg::AlignmentOverlay& overlay, Session* s) {
  static const std::string plus_keys = "qwerty", minus_keys = "asdfgh";
  if (key < 0) return KeyAction::None;
  const auto plus = plus_keys.find(static_cast<char>(key)), minus = minus_keys.find(static_cast<char>(key));
  if (key < 128 && (plus != std::string::npos || minus != std::string::npos)) {
    const int i = static_cast<int>(plus != std::string::npos ? plus : minus);
    const double step = i < 3 ? s->rotation_step_rad : s->translation_step_mm;
    s->params[i] += plus != std::string::npos ? step : -step;
    print_transform(*s);
    return KeyAction::Redraw;
  }
  const int n = overlay.num_frames();
  const std::vector<int>& keyframes = overlay.keyframes();
  switch (key) {
    case '+': case '=': case '-':
      s->rotation_step_rad *= key == '-' ? 0.5 : 2.0;
      s->translation_step_mm *= key == '-' ? 0.5 : 2.0;
      std::cout << "step " << c3reg::number_text(s->rotation_step_rad) << " rad, "
                << c3reg::number_text(s->translation_step_mm) << " mm\n" << std::flush;
      return KeyAction::None;
    case ']': case '[': {
      // The nearest keyframe after (before) the current frame, wrapping around.
      int next = key == ']' ? keyframes.front() : keyframes.back();
      if (key == ']') {
        for (int k : keyframes) if (k > s->frame) { next = k; break; }
      } else {
        for (auto it = keyframes.rbegin(); it != keyframes.rend(); ++it) if (*it < s->frame) { next = *it; break; }
      }
      s->frame = next;
      break;
    }
    case 'n': s->frame = (s->frame + 1) % n; break;
    case 'p': s->frame = (s->frame + n - 1) % n; break;
    case 'm':
      s->options.mode = s->options.mode == c3reg::OverlayMode::Edges ? c3reg::OverlayMode::Shading : c3reg::OverlayMode::Edges;
      std::cout << "mode " << c3reg::overlay_mode_name(s->options.mode) << "\n" << std::flush;
      return KeyAction::Redraw;
    case 'o':
      s->options.target_edges = !s->options.target_edges;
      std::cout << "target depth edges " << (s->options.target_edges ? "on" : "off") << "\n" << std::flush;
      return KeyAction::Redraw;
    case 'z':
      s->params = s->start;
      print_transform(*s);
      return KeyAction::Redraw;
    case '?': case 'H': print_help(*s); return KeyAction::None;
    case 13: case 10: case 'S': return KeyAction::Save;
    case 27: case 'x': return KeyAction::Quit;
    default: return KeyAction::None;
  }
  std::cout << "frame " << s->frame << "\n" << std::flush;  // only the frame keys get here
  return KeyAction::Redraw;
}

std::string trackbar_name(int i) {
  return std::string("d ") + kParamNames[i] + (i < 3 ? " [mrad]" : " [0.1 mm]");
}

class Window {
 public:
  Window(c3reg::AlignmentOverlay* overlay, Session* session) : overlay_(*overlay), s_(*session) {
    try {
      cv::namedWindow(kWindow, cv::WINDOW_NORMAL | cv::WINDOW_KEEPRATIO | cv::WINDOW_GUI_EXPANDED);
      cv::resizeWindow(kWindow, overlay_.width_px(), overlay_.height_px());
      for (int i = 0; i < 6; ++i) {
        const int range = std::max(1, static_cast<int>(std::lround(s_.half_range[i] / kTrackbarUnit[i])));
        cv::createTrackbar(trackbar_name(i), kWindow, nullptr, range);
        cv::setTrackbarMin(trackbar_name(i), kWindow, -range);
      }
      cv::createTrackbar("frame", kWindow, nullptr, std::max(1, overlay_.num_frames() - 1));
      cv::createTrackbar("opacity [%]", kWindow, nullptr, 100);
    } catch (const cv::Exception& e) {
      c3reg::fail(std::string("cannot open the alignment window (") + e.what() +
                  "); use --overlay OUT.png for a headless overlay");
    }
    push_trackbars();
  }
  ~Window() { cv::destroyWindow(kWindow); }

  void redraw() {
    const auto t0 = Clock::now();
    c3reg::AlignmentView view = overlay_.compose(s_.frame, s_.params, s_.options);
    last_render_ms_ = milliseconds_since(t0);
    cv::imshow(kWindow, view.overlay);
    cv::setWindowTitle(kWindow, std::string(kWindow) + ": frame " + std::to_string(s_.frame) + ", " +
                                    c3reg::overlay_mode_name(s_.options.mode) + " (" +
                                    c3reg::number_text(last_render_ms_, 3) + " ms)");
  }
  double last_render_ms() const { return last_render_ms_; }

  // Moves the trackbars to the session's values (after a key changed them).
  void push_trackbars() {
    for (int i = 0; i < 6; ++i) {
      positions_[i] = static_cast<int>(std::lround((s_.params[i] - s_.start[i]) / kTrackbarUnit[i]));
      cv::setTrackbarPos(trackbar_name(i), kWindow, positions_[i]);
      positions_[i] = cv::getTrackbarPos(trackbar_name(i), kWindow);  // clamped to the range
    }
    positions_[6] = s_.frame;
    cv::setTrackbarPos("frame", kWindow, s_.frame);
    positions_[7] = static_cast<int>(std::lround(s_.options.opacity * 100));
    cv::setTrackbarPos("opacity [%]", kWindow, positions_[7]);
  }

  // Reads the trackbars the user moved into the session; true when something changed.
  bool pull_trackbars() {
    bool changed = false, transform_changed = false;
    for (int i = 0; i < 8; ++i) {
      const std::string name = i < 6 ? trackbar_name(i) : i == 6 ? "frame" : "opacity [%]";
      const int pos = cv::getTrackbarPos(name, kWindow);
      if (pos == positions_[i]) continue;
      positions_[i] = pos;
      changed = true;
      if (i < 6) {
        s_.params[i] = s_.start[i] + pos * kTrackbarUnit[i];
        transform_changed = true;
      } else if (i == 6) {
        s_.frame = std::min(pos, overlay_.num_frames() - 1);
        std::cout << "frame " << s_.frame << "\n" << std::flush;
      } else {
        s_.options.opacity = pos / 100.0;
      }
    }
    if (transform_changed) print_transform(s_);
    return changed;
  }

  bool closed() const { return cv::getWindowProperty(kWindow, cv::WND_PROP_VISIBLE) < 1; }

 private:
  c3reg::AlignmentOverlay& overlay_;
  Session& s_;
  int positions_[8] = {};
  double last_render_ms_ = 0;
};

// The window's loop: redraw on every change, until saved or quit. Returns the exit code.
int run_window(const c3reg::RunConfig& run, c3reg::AlignmentOverlay* overlay, Session* s, const Args& args) {
  Window window(overlay, s);
  print_help(*s);
  print_transform(*s);
  window.redraw();
  const bool scripted = !args.keys.empty();
  std::size_t next_key = 0;
  for (;;) {
    // Scripted keys still pass through waitKey, so the window is shown and redrawn between them.
    const int pressed = cv::waitKey(scripted ? 1 : 30);
    int key = pressed;
    if (scripted) {
      if (next_key == args.keys.size()) {
        std::cout << "end of --keys: quit without saving\n";
        return 0;
      }
      key = static_cast<unsigned char>(args.keys[next_key++]);
    } else if (window.closed()) {
      std::cout << "window closed: quit without saving\n";
      return 0;
    }
    bool redraw = window.pull_trackbars();
    const KeyAction action = handle_key(key, *overlay, s);
    if (action == KeyAction::Quit) {
      std::cout << "quit without saving (the config is unchanged)\n";
      return 0;
    }
    if (action == KeyAction::Save) {
      c3reg::update_sequence_config(run.config, c3reg::SequenceValue::InitialTransform,
                                    std::vector<double>(s->params.data(), s->params.data() + 6));
      std::cout << "saved sequence.initial_transform = [" << params_text(s->params) << "] to " << run.config.path()
                << "\n";
      return 0;
    }
    if (action == KeyAction::Redraw) {
      window.push_trackbars();
      redraw = true;
    }
    if (redraw) {
      window.redraw();
      if (scripted) std::cout << "rendered and composed in " << c3reg::number_text(window.last_render_ms(), 3) << " ms\n";
    }
  }
}

int run_align(const Args& args) {
  c3reg::Config config = c3reg::load_sequence_config(args.config, args.flags.all_sets());
  c3reg::Registry& registry = loaded_registry(plugin_folders(config, args.flags));
  const c3reg::RunConfig run = c3reg::resolve_run_config(std::move(config), registry);
  Session s;
  s.start = args.transform.empty() ? run.sequence.initial_transform : parse_transform_text(args.transform);
  s.params = s.start;
  s.half_range << c3reg::TransformParams::Constant(run.registration.rotation_bound_rad).head<3>(),
      c3reg::TransformParams::Constant(run.registration.translation_bound_mm).head<3>();
  s.options.mode = c3reg::overlay_mode_from_name(args.mode);
  s.options.opacity = args.opacity;
  s.options.target_edges = args.target_edges;
  if (args.overlay.empty()) {
    // Without this check OpenCV's GTK backend aborts the process with a message about the display.
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display)
      c3reg::fail("c3reg align: no display (DISPLAY is not set) for the alignment window; use --overlay OUT.png to "
                  "write the overlay without a window, or run under a virtual X server: xvfb-run -a c3reg align ...");
  }
  c3reg::AlignmentOverlay overlay(run, registry, args.scale);
  const std::vector<int>& keyframes = overlay.keyframes();
  if (args.keyframe >= static_cast<int>(keyframes.size()))
    c3reg::fail("--keyframe " + std::to_string(args.keyframe) + ": the config has " + std::to_string(keyframes.size()) +
                " keyframes (0 to " + std::to_string(keyframes.size() - 1) + ")");
  if (args.frame >= overlay.num_frames())
    c3reg::fail("--frame " + std::to_string(args.frame) + ": the sequence has " + std::to_string(overlay.num_frames()) +
                " frames (0 to " + std::to_string(overlay.num_frames() - 1) + ")");
  s.frame = args.frame >= 0 ? args.frame : keyframes[std::max(0, args.keyframe)];

  if (args.overlay.empty()) return run_window(run, &overlay, &s, args);
  const auto t0 = Clock::now();
  const c3reg::AlignmentView view = overlay.compose(s.frame, s.params, s.options);
  const double ms = milliseconds_since(t0);
  c3reg::write_image(args.overlay, view.overlay);
  std::cout << "wrote " << args.overlay << ": " << c3reg::overlay_mode_name(s.options.mode) << " overlay of frame "
            << s.frame << ", transform " << params_text(s.params) << ", rendered at " << overlay.preview_width_px()
            << "x" << overlay.preview_height_px() << " and composed in " << c3reg::number_text(ms, 3) << " ms\n";
  return 0;
}

}  // namespace

void add_align_command(CLI::App& app, Action* action) {
  auto* cmd = app.add_subcommand("align", "Align the initial model transform by hand: the frame overlaid with the "
                                          "mesh rendered at its camera pose (window, or --overlay PNG)");
  auto args = std::make_shared<Args>();
  cmd->add_option("config", args->config, "Sequence config (YAML, or a C3VD folder / its config.ini)")->required();
  add_config_flags(cmd, &args->flags, "sequence.pose_start_time_s=1.2", false, false);
  auto* frame = cmd->add_option("--frame", args->frame, "Video frame to overlay")->check(CLI::NonNegativeNumber);
  cmd->add_option("--keyframe", args->keyframe, "Registration keyframe to overlay, 0-based (default: 0, the first)")
      ->check(CLI::NonNegativeNumber)
      ->excludes(frame);
  cmd->add_option("--mode", args->mode, "edges: rendered depth edges (magenta); shading: Lambertian render blended in")
      ->check(CLI::IsMember({"edges", "shading"}))
      ->capture_default_str();
  cmd->add_option("--scale", args->scale, "Render at this fraction of the camera's size (preview)")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  cmd->add_option("--opacity", args->opacity, "Shading mode: weight of the render, 0-1")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_flag("--target-edges", args->target_edges,
                "Edges mode: also draw the target edges the registration compares (green; white where both): of "
                "the estimated depth, the grey frame or the edge image, as registration.domain says");
  auto* overlay = cmd->add_option("--overlay", args->overlay, "Write the overlay to this PNG and exit (no window)");
  cmd->add_option("--transform", args->transform,
                  "Start transform \"alpha,beta,gamma,tx,ty,tz\" (rad, mm; default: the config's initial_transform)");
  cmd->add_option("--keys", args->keys, "Feed these keys to the window instead of the keyboard (scripted test run)")
      ->excludes(overlay);
  cmd->callback([action, args]() { *action = [args]() { return run_align(*args); }; });
}

}  // namespace c3reg_app
