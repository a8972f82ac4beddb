// Synthetic sequences with a known ground truth: camera path in the lumen, a hidden T_gt, hand-eye calibration,
// a 63 Hz robot pose log, textured specular RGB frames with the optics' vignetting and blur, GAN-like target depth,
// the scope mask (and, when asked, the true depth).
#include "c3reg/synth/sequence.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/c3vd_codec.h"
#include "c3reg/config.h"
#include "c3reg/edges.h"
#include "c3reg/camera_model.h"
#include "c3reg/error.h"
#include "c3reg/frame_pattern.h"
#include "c3reg/hand_eye.h"
#include "c3reg/image_io.h"
#include "c3reg/machine.h"
#include "c3reg/mesh.h"
#include "c3reg/mesh_normals.h"
#include "c3reg/output_folder.h"
#include "c3reg/pose_log.h"
#include "c3reg/ray_table.h"
#include "c3reg/renderer.h"
#include "c3reg/stage_schedule.h"
#include "c3reg/synth/centerline.h"
#include "c3reg/synth/phantom.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"
#include "c3reg/version.h"
#include "rng.h"

namespace c3reg::synth {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Draws uniform doubles from the project's own generator, so sequences are the same on every standard library.
struct Draw {
  explicit Draw(uint64_t seed) : rng(seed) {}
  double uniform(double lo, double hi) { return lo + (hi - lo) * rng.uniform(); }
  double signed_magnitude(double lo, double hi) { return (rng.uniform() < 0.5 ? -1 : 1) * uniform(lo, hi); }
  Rng rng;
};

Eigen::Isometry3d random_pose(Draw& d, double max_angle_deg, double max_translation_mm) {
  TransformParams p;
  for (int i = 0; i < 3; ++i) p[i] = d.uniform(-max_angle_deg, max_angle_deg) * kPi / 180;
  for (int i = 3; i < 6; ++i) p[i] = d.uniform(-max_translation_mm, max_translation_mm);
  return transform_from_params(p);
}

// The Olympus omni camera's parameters for an image resampled by `scale`: pixel p' = (p + 0.5) s - 0.5, so
// ρ' = s ρ and f'(ρ') = s f(ρ' / s) keep every pixel's ray (the stretch matrix is unchanged).
YAML::Node scaled_omni_camera(const ComponentInfo& omni, double s) {
  YAML::Node cam;
  cam["plugin"] = "omni";
  for (const auto& spec : omni.params) {
    std::string v = spec.default_value;
    double x = std::strtod(v.c_str(), nullptr);
    if (spec.name == "width_px" || spec.name == "height_px") cam[spec.name] = std::lround(x * s);
    else if (spec.name == "cx" || spec.name == "cy") cam[spec.name] = (x + 0.5) * s - 0.5;
    else if (spec.name == "a0") cam[spec.name] = x * s;
    else if (spec.name == "a2") cam[spec.name] = x / s;
    else if (spec.name == "a3") cam[spec.name] = x / (s * s);
    else if (spec.name == "a4") cam[spec.name] = x / (s * s * s);
    else cam[spec.name] = v;
  }
  return cam;
}

// Radius (px) of the synthetic scope's image circle about the frame's centre: the mask's edge, and the rim the
// vignetting darkens towards.
double scope_rim_radius_px(int w, int h) { return 0.5 * std::hypot(w, h) * 0.86; }

// Olympus frames are black outside a rounded octagon; the mask is that shape, as the scope's would be.
cv::Mat scope_mask(int w, int h) {
  cv::Mat mask(h, w, CV_8U, cv::Scalar(255));
  const double cx = 0.5 * (w - 1), cy = 0.5 * (h - 1), r = scope_rim_radius_px(w, h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (std::hypot(u - cx, v - cy) > r) mask.at<uint8_t>(v, u) = 0;
  return mask;
}

struct Appearance {
  std::string texture;
  double light_falloff_mm = 25;  // distance at which the scope's light has dropped to half
  double specular_strength = 0.6, shininess = 40;  // the strength is SequenceSynthSettings'
};

// Colour of one pixel: solid texture times the light at the camera (inverse-square-like falloff) with a
// Blinn-Phong highlight, which is where the lubricated mucosa of a real phantom glints.
// `vignette` scales the light that reaches the sensor (1 at the centre), before the noise, as the optics do.
cv::Vec3b shade(const Appearance& a, const Eigen::Vector3f& albedo, float cos_theta, float distance_mm, float noise,
                float vignette) {
  const float falloff = 1.0f / (1.0f + std::pow(distance_mm / static_cast<float>(a.light_falloff_mm), 2.0f));
  const float diffuse = (0.15f + 0.85f * cos_theta) * falloff * 1.6f;
  const float specular = static_cast<float>(a.specular_strength) * std::pow(cos_theta, static_cast<float>(a.shininess)) * falloff * 2.0f;
  cv::Vec3b out;
  for (int c = 0; c < 3; ++c) {
    float linear = (albedo[c] * diffuse + specular) * vignette + noise;
    float srgb = std::pow(std::clamp(linear, 0.0f, 1.0f), 1.0f / 2.2f);
    out[2 - c] = static_cast<uint8_t>(std::lround(255.0f * srgb));  // BGR for OpenCV
  }
  return out;
}

// A smooth relative distortion field over the image, as a depth network's low-frequency bias.
cv::Mat distortion_field(int w, int h, double amplitude, Draw& d) {
  cv::Mat field(h, w, CV_32F, cv::Scalar(0));
  struct Wave { double fx, fy, phase, amp; };
  std::vector<Wave> waves;
  for (int i = 0; i < 4; ++i)
    waves.push_back({d.uniform(-1.5, 1.5), d.uniform(-1.5, 1.5), d.uniform(0, 2 * kPi), amplitude / 2 * d.uniform(0.5, 1)});
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      double x = static_cast<double>(u) / w, y = static_cast<double>(v) / h, s = 0;
      for (const auto& wv : waves) s += wv.amp * std::sin(2 * kPi * (wv.fx * x + wv.fy * y) + wv.phase);
      field.at<float>(v, u) = static_cast<float>(s);
    }
  return field;
}

// A given centreline may run past the mesh's open ends (the GCA colon's does, by about 130 mm): a camera there
// would be outside the surface. Keeps the run of points that have mesh within 1.3 times the median wall distance.
std::vector<Eigen::Vector3d> trim_to_mesh(const std::vector<Eigen::Vector3d>& line, const Mesh& mesh) {
  std::vector<double> nearest(line.size(), 1e300);
  for (std::size_t i = 0; i < line.size(); ++i)
    for (const auto& v : mesh.vertices_mm) nearest[i] = std::min(nearest[i], (v.cast<double>() - line[i]).squaredNorm());
  std::vector<double> sorted = nearest;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double limit = 1.69 * sorted[sorted.size() / 2];  // (1.3 × median distance)²
  std::size_t first = 0, last = line.size();
  while (first < last && nearest[first] > limit) ++first;
  while (last > first && nearest[last - 1] > limit) --last;
  if (last - first < 2) fail("synth sequence: the centreline does not run inside the mesh");
  return std::vector<Eigen::Vector3d>(line.begin() + static_cast<long>(first), line.begin() + static_cast<long>(last));
}

}  // namespace

// The registry's omni camera at image_scale, and (camera_yaml) the config section that makes it.
std::unique_ptr<CameraModel> synthetic_camera(const Registry& registry, double image_scale,
                                              YAML::Node* camera_yaml = nullptr) {
  const ComponentInfo& omni = registry.require(ComponentKind::Camera, "omni");
  const YAML::Node yaml = scaled_omni_camera(omni, image_scale);
  if (camera_yaml) *camera_yaml = yaml;
  return registry.create<CameraModel>("omni", default_params(omni, yaml));
}

cv::Size synthetic_frame_size(const Registry& registry, double image_scale) {
  const auto camera = synthetic_camera(registry, image_scale);
  return cv::Size(camera->width_px(), camera->height_px());
}

TrajectoryType trajectory_from_name(const std::string& name) {
  if (name == "simple") return TrajectoryType::Simple;
  if (name == "moderate") return TrajectoryType::Moderate;
  if (name == "complex") return TrajectoryType::Complex;
  fail("unknown trajectory '" + name + "': expected simple, moderate or complex");
}

void synthesize_sequence(const SequenceSynthSettings& s, const Registry& registry, std::ostream& log) {
  if (s.frames < 1) fail("synth sequence: --frames must be at least 1");
  if (std::find(colon_texture_names().begin(), colon_texture_names().end(), s.texture) == colon_texture_names().end())
    colon_texture(Eigen::Vector3f::Zero(), s.texture);  // throws with the valid names
  refuse_output_over_inputs(s.out_dir, {s.mesh_path, s.centerline_path});
  StagedDir staged(s.out_dir, s.overwrite);
  const std::string dir = staged.path();
  Draw draw(s.seed * 0x9E3779B97F4A7C15ull + 17);

  Mesh mesh = load_obj(s.mesh_path);
  std::vector<Eigen::Vector3d> centerline;
  if (s.centerline_path.empty()) {
    try {
      centerline = estimate_centerline(mesh, 1.0);
    } catch (const Error& e) {
      fail(s.mesh_path + ": " + e.what());  // the estimate knows the mesh, not its file
    }
  } else {
    centerline = resample_polyline(read_centerline(s.centerline_path), 1.0);
  }
  centerline = trim_to_mesh(centerline, mesh);
  std::vector<double> radius = estimate_lumen_radius(mesh, centerline);
  const double length = polyline_length(centerline);
  const double duration = (s.frames - 1) / s.frame_rate_hz;
  const double travel = duration * s.speed_mm_s;
  // Keep the camera off the open ends, and keep lumen ahead of it: looking out of an open end shows one circle
  // and no folds, which no real colonoscopy frame looks like.
  const double margin = 25, view_ahead = 90;
  if (length < travel + margin + view_ahead)
    fail(s.mesh_path + ": the lumen is " + std::to_string(std::lround(length)) + " mm long, too short for " +
         std::to_string(s.frames) + " frames at " + std::to_string(s.speed_mm_s) + " mm/s (needs " +
         std::to_string(std::lround(travel + margin + view_ahead)) + " mm)");
  TrajectorySettings ts;
  ts.seed = s.seed;
  ts.speed_mm_s = s.speed_mm_s;
  ts.stop_go_period_s = s.stop_go_period_s;
  ts.start_offset_mm = s.start_mm >= 0 ? s.start_mm : draw.uniform(margin, length - travel - view_ahead);

  // Clocks: the video's frame f is at pose-log time pose_start + f / fps. A real log starts before the video.
  const double pose_start_time_s = 1.0;
  std::vector<double> frame_times, log_times;
  for (int f = 0; f < s.frames; ++f) frame_times.push_back(f / s.frame_rate_hz);
  const double log_from = -pose_start_time_s + 0.5, log_to = duration + 0.5;  // trajectory time
  for (double t = log_from; t <= log_to; t += 1.0 / s.pose_rate_hz) log_times.push_back(t);
  std::vector<Eigen::Isometry3d> C_frames = make_trajectory(centerline, radius, s.trajectory, frame_times, ts);
  std::vector<Eigen::Isometry3d> C_log = make_trajectory(centerline, radius, s.trajectory, log_times, ts);

  // The hidden model transform, and the hand-eye calibration that relates the robot to the camera (eq. 2).
  const Eigen::Isometry3d T_gt = random_pose(draw, 30, 60);
  HandEye he;
  he.X = random_pose(draw, 25, 40);
  he.A_cal = random_pose(draw, 60, 300);
  const Eigen::Isometry3d W = random_pose(draw, 60, 300);  // world <- robot base
  he.B_cal = W * he.A_cal * he.X;
  TransformParams perturb;
  for (int i = 0; i < 3; ++i)
    perturb[i] = draw.signed_magnitude(s.perturb_rotation_min_deg, s.perturb_rotation_max_deg) * kPi / 180;
  for (int i = 3; i < 6; ++i) perturb[i] = draw.signed_magnitude(s.perturb_translation_min_mm, s.perturb_translation_max_mm);
  // T_initial is composed once the seen region is known (after the frames are rendered).
  // The calibration error, from a draw of its own so that sequences without one stay as they were.
  HandEye he_config = he;
  Eigen::Isometry3d E_handeye_error = Eigen::Isometry3d::Identity();
  if (s.handeye_error_deg > 0 || s.handeye_error_mm > 0) {
    Draw he_draw(s.seed * 0xBF58476D1CE4E5B9ull + 29);
    auto direction = [&he_draw]() {
      Eigen::Vector3d d;
      do d = Eigen::Vector3d(he_draw.uniform(-1, 1), he_draw.uniform(-1, 1), he_draw.uniform(-1, 1));
      while (d.norm() < 0.1 || d.norm() > 1);
      return d.normalized();
    };
    E_handeye_error.linear() = Eigen::AngleAxisd(s.handeye_error_deg * kPi / 180, direction()).toRotationMatrix();
    E_handeye_error.translation() = s.handeye_error_mm * direction();
    he_config.X = he.X * E_handeye_error;
  }

  std::vector<double> pose_times;
  std::vector<Eigen::Isometry3d> robot_poses;
  for (std::size_t i = 0; i < log_times.size(); ++i) {
    // The log's own clock reads pose_start + t; --time-offset shifts it against the video.
    pose_times.push_back(log_times[i] + pose_start_time_s + s.time_offset_s);
    robot_poses.push_back(robot_pose_from_camera(he, T_gt * C_log[i]));
  }
  write_pose_log(join_path(dir, "pose.txt"), pose_times, robot_poses);

  YAML::Node camera_yaml;
  const auto camera = synthetic_camera(registry, s.image_scale, &camera_yaml);
  const ComponentInfo& embree = registry.require(ComponentKind::Renderer, "embree");
  auto renderer = registry.create<Renderer>("embree", default_params(embree));
  renderer->set_mesh(mesh);
  const int w = camera->width_px(), h = camera->height_px();
  cv::Mat mask = scope_mask(w, h);
  write_image(join_path(dir, "mask.png"), mask);
  RayTable rays = make_ray_table(*camera, mask);
  make_dirs(join_path(dir, kSynthRgbFolder));
  make_dirs(join_path(dir, "depth"));
  if (s.write_true_depth) make_dirs(join_path(dir, kSynthTrueDepthFolder));
  if (s.write_edge_images) make_dirs(join_path(dir, kSynthEdgesFolder));
  const cv::Mat edge_valid = s.write_edge_images ? make_valid_mask(mask, EdgeSettings().border_erosion_px) : cv::Mat();
  const std::vector<Eigen::Vector3f> normals = s.smooth_shading ? vertex_normals(mesh) : std::vector<Eigen::Vector3f>();
  const double rim_radius_px = scope_rim_radius_px(w, h);
  // Flat shading takes the renderer's cosine with the face normal; smooth shading computes its own from the hit.
  const unsigned outputs = kRenderDepth | kRenderHitPoint | (s.smooth_shading ? kRenderPrimitive : kRenderShading);
  Appearance appearance;
  appearance.texture = s.texture;
  appearance.specular_strength = s.specular_strength;
  RenderResult r;
  Eigen::Vector3d seen_sum_model_mm = Eigen::Vector3d::Zero();
  double seen_count = 0;
  log << "c3reg synth sequence: " << s.frames << " frames " << w << "x" << h << ", mesh " << mesh.triangle_count()
      << " triangles, lumen " << std::lround(length) << " mm, trajectory starts at " << std::lround(ts.start_offset_mm)
      << " mm\n";
  for (int f = 0; f < s.frames; ++f) {
    renderer->render(rays, C_frames[f], outputs, &r);
    const Eigen::Vector3f camera_centre_model = C_frames[f].translation().cast<float>();
    cv::Mat rgb(h, w, CV_8UC3, cv::Scalar(0, 0, 0));
    const uint64_t frame_seed = s.seed * 1000003ull + static_cast<uint64_t>(f);
#pragma omp parallel for schedule(static)
    for (int v = 0; v < h; ++v) {
      Rng noise(frame_seed * 7919ull + static_cast<uint64_t>(v));
      for (int u = 0; u < w; ++u) {
        const float depth = r.depth_mm.at<float>(v, u);
        if (depth <= 0) continue;
        const cv::Vec3f p = r.hit_point_model.at<cv::Vec3f>(v, u);
        const Eigen::Vector3f albedo = colon_texture(Eigen::Vector3f(p[0], p[1], p[2]), appearance.texture);
        float cos_theta;
        if (s.smooth_shading) {
          const Eigen::Vector3f hit(p[0], p[1], p[2]), to_camera = (camera_centre_model - hit).normalized();
          cos_theta = std::min(1.0f, std::abs(interpolated_normal(mesh, normals, r.primitive_id.at<int>(v, u), hit).dot(to_camera)));
        } else {
          cos_theta = (r.shading.at<float>(v, u) - 0.1f) / 0.9f;
        }
        const float distance = depth / std::max(1e-3f, rays.ray_camera[rays.index(u, v)].z());
        const double rim = std::hypot(u - 0.5 * (w - 1), v - 0.5 * (h - 1)) / rim_radius_px;
        rgb.at<cv::Vec3b>(v, u) = shade(appearance, albedo, cos_theta, distance, 0.01f * static_cast<float>(noise.normal()),
                                        static_cast<float>(1 - s.vignetting * rim * rim));
      }
    }
    // Every 4th pixel of every 4th row is plenty for a centroid.
    for (int v = 0; v < h; v += 4)
      for (int u = 0; u < w; u += 4)
        if (r.depth_mm.at<float>(v, u) > 0) {
          const cv::Vec3f p = r.hit_point_model.at<cv::Vec3f>(v, u);
          seen_sum_model_mm += Eigen::Vector3d(p[0], p[1], p[2]);
          seen_count += 1;
        }
    const std::string name = frame_name(kSynthRgbPattern, f);  // the depth file's name too
    if (s.lens_blur_px > 0) cv::GaussianBlur(rgb, rgb, cv::Size(0, 0), s.lens_blur_px * s.image_scale);
    write_image(join_path(join_path(dir, kSynthRgbFolder), name), rgb);
    if (s.write_true_depth) {
      cv::Mat true_depth = r.depth_mm.clone();
      true_depth.setTo(0, mask == 0);
      write_image(join_path(join_path(dir, kSynthTrueDepthFolder), name), encode_depth_u16(true_depth));
    }

    // Target depth as a network would predict it: a per-frame scale error, a smooth distortion, noise, and the
    // smoothness of a generator's output; "far" where nothing was hit.
    Draw frame_draw(frame_seed ^ 0xD1B54A32D192ED03ull);
    const double scale = 1 + frame_draw.uniform(-s.depth_scale_error, s.depth_scale_error);
    cv::Mat distortion = distortion_field(w, h, s.depth_distortion, frame_draw);
    cv::Mat depth(h, w, CV_32F);
    Rng depth_noise(frame_seed * 31ull + 5);
    for (int v = 0; v < h; ++v)
      for (int u = 0; u < w; ++u) {
        float d = r.depth_mm.at<float>(v, u);
        depth.at<float>(v, u) =
            d <= 0 ? 100.0f
                   : static_cast<float>(d * scale * (1 + distortion.at<float>(v, u)) + s.depth_noise_mm * depth_noise.normal());
      }
    cv::GaussianBlur(depth, depth, cv::Size(0, 0), 1.2 * s.image_scale + 0.3);
    depth.setTo(0, mask == 0);
    const cv::Mat depth_u16 = encode_depth_u16(depth);
    write_image(join_path(join_path(dir, "depth"), name), depth_u16);
    if (s.write_edge_images) {
      // Of the depth as written: the depth domain reading depth/ finds exactly these edges at full size.
      KeyframeFeatures edges;
      compute_edge_features(decode_depth_u16(depth_u16), edge_valid, EdgeSettings(), kNeedEdges, &edges);
      write_image(join_path(join_path(dir, kSynthEdgesFolder), name), edges.edges * 255);
    }
    if ((f + 1) % 20 == 0 || f + 1 == s.frames) log << "  frame " << f + 1 << "/" << s.frames << "\n" << std::flush;
  }

  if (seen_count == 0) fail(s.mesh_path + ": the camera sees no surface in any frame");
  const Eigen::Vector3d pivot_model_mm = s.perturb_pivot == SequenceSynthSettings::PerturbPivot::SeenRegion
                                             ? Eigen::Vector3d(seen_sum_model_mm / seen_count)
                                             : Eigen::Vector3d::Zero();
  const Eigen::Translation3d to_pivot(pivot_model_mm);
  // With a calibration error the config's cameras are G · B · E (camera_refinement.h), and the model transform that
  // fits them best is G · T_gt: a manual alignment, done through those cameras, is off from that, not from T_gt.
  const Eigen::Isometry3d G = he_config.X.isApprox(he.X, 0)
                                  ? Eigen::Isometry3d::Identity()  // exactly: sequences without an error stay as they were
                                  : Eigen::Isometry3d(he.B_cal * E_handeye_error.inverse() * he.B_cal.inverse());
  const Eigen::Isometry3d T_initial = G * T_gt * to_pivot * transform_from_params(perturb) * to_pivot.inverse();

  auto row_major = [](const Eigen::Isometry3d& T) { return flow_list(matrix_row_major(T)); };
  TransformParams p_init = params_from_transform(T_initial), p_gt = params_from_transform(T_gt);
  YAML::Node config;
  YAML::Node seq;
  seq["mesh"] = s.mesh_path[0] == '/' ? s.mesh_path : std::string(std::filesystem::absolute(s.mesh_path).lexically_normal());
  seq["rgb_folder"] = kSynthRgbFolder;
  seq["rgb_pattern"] = kSynthRgbPattern;
  seq["mask"] = "mask.png";
  seq["pose_log"] = "pose.txt";
  seq["frame_rate_hz"] = s.frame_rate_hz;
  seq["pose_start_time_s"] = pose_start_time_s;
  seq["num_frames"] = s.frames;
  seq["X"] = row_major(he_config.X);
  seq["A_cal"] = row_major(he.A_cal);
  seq["B_cal"] = row_major(he.B_cal);
  seq["initial_transform"] = flow_list(std::vector<double>(p_init.data(), p_init.data() + 6));
  config["sequence"] = seq;
  config["camera"] = camera_yaml;
  config["renderer"] = "embree";
  YAML::Node depth_est;
  depth_est["plugin"] = "files";
  depth_est["folder"] = "depth";
  config["depth_estimator"] = depth_est;
  // Gradient correlation, not the paper's edge product: on this GAN-like depth, a search of the finest stage started
  // at the truth stays there with depth_gc and walks 0.2-0.7 mm away with edge_product (up to 0.85 mm even on the
  // true depth; benchmarks/loss_bias.sh, docs/results.md "Where the loss puts its minimum"). The template for real
  // recordings keeps edge_product: the paper found it the more robust to a real network's errors.
  config["loss"] = "depth_gc";
  // The measured coarse-to-fine schedule (stage_schedule.h), written out so that the config shows what it runs:
  // stage images about 169, 338 and 675 px wide whatever the sequence's resolution (on half-resolution sequences a
  // first stage of 84 px scored the start below the truth, and a finest stage of 338 px left CT colons 0.3-1 mm
  // off, docs/results.md).
  YAML::Node registration;
  registration["scales"] = flow_list(stage_scales_for_width(w));
  config["registration"] = registration;
  config["optimizer"] = default_optimizer_stages_yaml(registration["scales"].size());
  config["seed"] = static_cast<long>(s.seed);
  std::ostringstream header;
  header << "# Synthetic sequence made by c3reg " << C3REG_VERSION << " (" << C3REG_GIT_COMMIT << "): seed " << s.seed
         << ", trajectory " << (s.trajectory == TrajectoryType::Simple ? "simple" : s.trajectory == TrajectoryType::Moderate ? "moderate" : "complex")
         << (s.stop_go_period_s > 0 ? " (stop-and-go, period " + number_text(s.stop_go_period_s) + " s)" : "")
         << ", texture " << s.texture << ", specular " << number_text(s.specular_strength)
         << (s.smooth_shading ? ", smooth" : ", flat") << " shading, vignetting " << number_text(s.vignetting)
         << ", lens blur " << number_text(s.lens_blur_px) << " px"
         << (s.time_offset_s != 0 ? ", pose log shifted by " + number_text(s.time_offset_s) + " s" : "")
         << (s.handeye_error_deg > 0 || s.handeye_error_mm > 0
                 ? ", X off by " + number_text(s.handeye_error_deg) + " deg and " + number_text(s.handeye_error_mm) + " mm"
                 : "")
         << ".\n# The ground truth is in gt.yaml, which registration never reads.\n";
  AtomicFile config_file(join_path(dir, "config.yaml"));
  config_file.write(header.str() + yaml_text(config));
  config_file.commit();

  YAML::Node gt;
  YAML::Node gtT;
  gtT["params"] = flow_list(std::vector<double>(p_gt.data(), p_gt.data() + 6));
  gtT["matrix_row_major"] = row_major(T_gt);
  gt["ground_truth_transform"] = gtT;
  YAML::Node init;
  init["params"] = flow_list(std::vector<double>(p_init.data(), p_init.data() + 6));
  init["matrix_row_major"] = row_major(T_initial);
  gt["initial_transform"] = init;
  gt["perturbation_params"] = flow_list(std::vector<double>(perturb.data(), perturb.data() + 6));
  // T_initial = G · T_gt · P · D(perturbation_params) · P⁻¹, P the translation to this point (model frame, mm), G
  // the identity unless --handeye-error (then B_cal · E⁻¹ · B_cal⁻¹, E = hand_eye_error).
  gt["perturbation_pivot_model_mm"] = flow_list(std::vector<double>(pivot_model_mm.data(), pivot_model_mm.data() + 3));
  gt["perturbation_pivot"] = s.perturb_pivot == SequenceSynthSettings::PerturbPivot::SeenRegion ? "seen_region" : "model_origin";
  // What registration takes on trust and may refine: the true hand-eye X (the config's is X · hand_eye_error) and
  // the true pose-log time of frame 0 (the config's is what it would be without --time-offset).
  gt["hand_eye_X_row_major"] = row_major(he.X);
  gt["hand_eye_error"] = transform_yaml(E_handeye_error);
  gt["pose_start_time_s"] = pose_start_time_s + s.time_offset_s;
  gt["seed"] = static_cast<long>(s.seed);
  gt["machine"] = machine_summary();
  gt["c3reg_version"] = C3REG_VERSION;
  // One pose a line, as the config's matrices: 16 row-major values each.
  YAML::Node poses(YAML::NodeType::Sequence);
  for (const auto& C : C_frames) poses.push_back(row_major(T_gt * C));
  gt["camera_poses_T_world_camera_row_major"] = poses;
  AtomicFile gt_file(join_path(dir, "gt.yaml"));
  gt_file.write("# Ground truth of a synthetic c3reg sequence: T_world_model (mm, rad). Registration never reads this.\n" +
                yaml_text(gt));
  gt_file.commit();
  staged.commit();
  log << "wrote " << staged.final_path() << "\n";
}

}  // namespace c3reg::synth
