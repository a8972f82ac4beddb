// Synthetic camera paths along a lumen centreline (see c3reg/synth/trajectory.h).
#include "c3reg/synth/trajectory.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "c3reg/error.h"
#include "c3reg/synth/centerline.h"
#include "rng.h"

namespace c3reg::synth {
namespace {

using Vec3 = Eigen::Vector3d;

// The centreline as a function of arc length, with a rotation-minimising frame (no twist about the tangent, so a
// camera that follows it does not roll by itself).
class LumenPath {
 public:
  LumenPath(const std::vector<Vec3>& points, const std::vector<double>& radius) : points_(points), radius_(radius) {
    const std::size_t n = points.size();
    arc_.assign(n, 0.0);
    for (std::size_t i = 1; i < n; ++i) arc_[i] = arc_[i - 1] + (points[i] - points[i - 1]).norm();
    if (!(arc_.back() > 0)) fail("make_trajectory: the centreline has zero length");
    // Tangents from a window of about 5 mm smooth out the polyline's corners (an estimated centreline wiggles).
    tangent_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      std::size_t lo = i, hi = i;
      while (lo > 0 && arc_[i] - arc_[lo] < 2.5) --lo;
      while (hi + 1 < n && arc_[hi] - arc_[i] < 2.5) ++hi;
      tangent_[i] = (points[hi] - points[lo]).normalized();
    }
    normal_.resize(n);
    const Vec3 t0 = tangent_[0];
    Eigen::Index least;
    t0.cwiseAbs().minCoeff(&least);
    normal_[0] = (Vec3::Unit(least) - t0[least] * t0).normalized();
    for (std::size_t i = 1; i < n; ++i) {  // parallel transport: rotate by the turn between the two tangents
      const Eigen::Quaterniond turn = Eigen::Quaterniond::FromTwoVectors(tangent_[i - 1], tangent_[i]);
      const Vec3 m = turn * normal_[i - 1];
      normal_[i] = (m - m.dot(tangent_[i]) * tangent_[i]).normalized();
    }
  }

  double length() const { return arc_.back(); }

  struct Sample {
    Vec3 centre;
    Eigen::Matrix3d R_model_frame;  // columns: normal, binormal, tangent
    double radius_mm;
  };

  Sample at(double s) const {
    const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
    const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(it - arc_.begin()), 1, arc_.size() - 1);
    const double span = arc_[k] - arc_[k - 1];
    const double w = span > 0 ? std::clamp((s - arc_[k - 1]) / span, 0.0, 1.0) : 0.0;
    Sample out;
    out.centre = (1 - w) * points_[k - 1] + w * points_[k];
    out.radius_mm = (1 - w) * radius_[k - 1] + w * radius_[k];
    const Vec3 t = ((1 - w) * tangent_[k - 1] + w * tangent_[k]).normalized();
    Vec3 n = (1 - w) * normal_[k - 1] + w * normal_[k];
    n = (n - n.dot(t) * t).normalized();
    out.R_model_frame.col(0) = n;
    out.R_model_frame.col(1) = t.cross(n);
    out.R_model_frame.col(2) = t;
    return out;
  }

 private:
  const std::vector<Vec3>& points_;
  const std::vector<double>& radius_;
  std::vector<double> arc_;
  std::vector<Vec3> tangent_, normal_;
};

}  // namespace

std::vector<Eigen::Isometry3d> make_trajectory(const std::vector<Vec3>& centerline,
                                               const std::vector<double>& lumen_radius_mm, TrajectoryType type,
                                               const std::vector<double>& times_s, const TrajectorySettings& s) {
  if (centerline.size() < 2) fail("make_trajectory: the centreline needs at least two points");
  if (lumen_radius_mm.size() != centerline.size())
    fail("make_trajectory: " + std::to_string(lumen_radius_mm.size()) + " lumen radii for " +
         std::to_string(centerline.size()) + " centreline points");
  if (!(s.speed_mm_s >= 0)) fail("make_trajectory: speed_mm_s must be >= 0");
  if (!(s.helix_radius_fraction >= 0 && s.helix_radius_fraction < 1))
    fail("make_trajectory: helix_radius_fraction must be in [0, 1)");
  if (!(s.helix_period_s > 0 && s.pitch_period_s > 0 && s.yaw_period_s > 0))
    fail("make_trajectory: helix_period_s, pitch_period_s and yaw_period_s must be > 0");
  if (!(s.fold_reach >= 0 && s.fold_reach < 1)) fail("make_trajectory: fold_reach must be in [0, 1)");
  if (!(s.stop_go_period_s >= 0)) fail("make_trajectory: stop_go_period_s must be >= 0");

  const LumenPath path(centerline, lumen_radius_mm);
  Rng rng(s.seed);
  const double helix_phase = rng.uniform(0.0, 2 * M_PI);
  const double pitch_phase = rng.uniform(0.0, 2 * M_PI);
  const double yaw_phase = rng.uniform(0.0, 2 * M_PI);
  const double amplitude_rad = s.pitch_yaw_amplitude_deg * M_PI / 180.0;
  const Eigen::Matrix3d R_start = path.at(s.start_offset_mm).R_model_frame;
  // Drawn after the other phases, so that constant-speed paths stay exactly what they were.
  const double stop_go_phase1 = s.stop_go_period_s > 0 ? rng.uniform(0.0, 2 * M_PI) : 0;
  const double stop_go_phase2 = s.stop_go_period_s > 0 ? rng.uniform(0.0, 2 * M_PI) : 0;
  // The warped clock: the integral from 0 to t of the rate in the header.
  const auto motion_time = [&](double t) {
    if (s.stop_go_period_s <= 0) return t;
    double u = t;
    for (const auto& [period, phase] : {std::pair{s.stop_go_period_s, stop_go_phase1},
                                        std::pair{s.stop_go_period_s * (1 + std::sqrt(5.0)) / 2, stop_go_phase2}})
      u -= period / (4 * M_PI) * (std::sin(2 * M_PI * t / period + phase) - std::sin(phase));
    return u;
  };

  std::vector<Eigen::Isometry3d> poses;
  poses.reserve(times_s.size());
  for (double clock_t : times_s) {
    const double t = motion_time(clock_t);
    const double arc = s.start_offset_mm + s.speed_mm_s * t;
    if (!(arc >= 0 && arc <= path.length()))
      fail("make_trajectory: at t = " + std::to_string(clock_t) + " s the camera would be " + std::to_string(arc) +
           " mm along a centreline of " + std::to_string(path.length()) + " mm (start_offset_mm + speed_mm_s * t)");
    const LumenPath::Sample here = path.at(arc);
    const double safe_offset = (1.0 - s.fold_reach) * here.radius_mm - s.min_wall_clearance_mm;
    if (safe_offset < 0)
      fail("make_trajectory: the lumen (radius " + std::to_string(here.radius_mm) + " mm at " + std::to_string(arc) +
           " mm) is too narrow for min_wall_clearance_mm = " + std::to_string(s.min_wall_clearance_mm));
    Eigen::Isometry3d T_model_camera = Eigen::Isometry3d::Identity();
    if (type == TrajectoryType::Simple) {
      T_model_camera.linear() = R_start;
      T_model_camera.translation() = here.centre;
    } else {
      const double orbit = std::min(s.helix_radius_fraction * here.radius_mm, safe_offset);
      const double angle = helix_phase + 2 * M_PI * t / s.helix_period_s;
      T_model_camera.translation() = here.centre + orbit * (std::cos(angle) * here.R_model_frame.col(0) +
                                                            std::sin(angle) * here.R_model_frame.col(1));
      Eigen::Matrix3d R = here.R_model_frame;
      if (type == TrajectoryType::Complex) {
        const double yaw = amplitude_rad * std::sin(2 * M_PI * t / s.yaw_period_s + yaw_phase);
        const double pitch = amplitude_rad * std::sin(2 * M_PI * t / s.pitch_period_s + pitch_phase);
        R = R * Eigen::AngleAxisd(yaw, Vec3::UnitY()).toRotationMatrix() *
            Eigen::AngleAxisd(pitch, Vec3::UnitX()).toRotationMatrix();
      }
      T_model_camera.linear() = R;
    }
    poses.push_back(T_model_camera);
  }
  return poses;
}

std::vector<double> estimate_lumen_radius(const Mesh& mesh, const std::vector<Vec3>& centerline) {
  if (centerline.empty()) fail("estimate_lumen_radius: empty centreline");
  if (mesh.vertices_mm.empty()) fail("estimate_lumen_radius: empty mesh");
  const std::size_t n = centerline.size();
  std::vector<Eigen::Vector3f> c(n);
  for (std::size_t i = 0; i < n; ++i) c[i] = centerline[i].cast<float>();
  std::vector<std::vector<float>> claimed(n);
  for (const Eigen::Vector3f& p : mesh.vertices_mm) {
    float best = std::numeric_limits<float>::infinity();
    std::size_t nearest = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const float d = (p - c[i]).squaredNorm();
      if (d < best) best = d, nearest = i;
    }
    claimed[nearest].push_back(std::sqrt(best));
  }
  std::vector<double> radius(n, -1.0);
  for (std::size_t i = 0; i < n; ++i) {
    auto& d = claimed[i];
    if (d.empty()) continue;
    const auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    radius[i] = *mid;
  }
  // Unclaimed points (closer spacing than the vertices) borrow from the nearest claimed neighbour.
  for (std::size_t i = 0; i < n; ++i) {
    if (radius[i] >= 0) continue;
    for (std::size_t k = 1; k < n; ++k) {
      if (i >= k && claimed[i - k].size()) { radius[i] = radius[i - k]; break; }
      if (i + k < n && claimed[i + k].size()) { radius[i] = radius[i + k]; break; }
    }
  }
  for (double r : radius)
    if (r < 0) fail("estimate_lumen_radius: no vertex is near the centreline");
  return radius;
}

Eigen::Isometry3d pose_down_lumen(const Mesh& mesh, const std::string& centerline_path, double fraction) {
  const std::vector<Vec3> centerline = centerline_path.empty()
                                           ? estimate_centerline(mesh, 1.0)
                                           : resample_polyline(read_centerline(centerline_path), 1.0);
  TrajectorySettings settings;
  settings.start_offset_mm = fraction * polyline_length(centerline);
  return make_trajectory(centerline, estimate_lumen_radius(mesh, centerline), TrajectoryType::Simple, {0.0},
                         settings)[0];
}

}  // namespace c3reg::synth
