// Procedural colon phantom (see c3reg/synth/phantom.h): a tube grid around an analytic, gently curved centreline,
// with the wall's distance from the centreline composed of base radius, haustra, folds, polyps and relief.
#include "c3reg/synth/phantom.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "c3reg/error.h"
#include "noise.h"
#include "rng.h"

namespace c3reg::synth {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kCrescent = kTwoPi / 3.0;  // angle between neighbouring teniae
constexpr double kRingSpacingMm = 0.35;
constexpr int kDefaultSegments = 384;
// Curvature radius must stay this many times the largest wall radius so that the inner side of a bend never folds.
constexpr double kBendSafety = 3.5;
constexpr double kTableStepMm = 0.05;  // arc-length step of the frame table

double wrap_angle(double a) {  // to (-π, π]
  a = std::fmod(a + M_PI, kTwoPi);
  if (a < 0) a += kTwoPi;
  return a - M_PI;
}

struct Sinusoid {
  double amplitude, wavelength, phase;
  double value(double t) const { return amplitude * std::sin(kTwoPi * t / wavelength + phase); }
  double d1(double t) const { return amplitude * (kTwoPi / wavelength) * std::cos(kTwoPi * t / wavelength + phase); }
  double d2(double t) const {
    const double k = kTwoPi / wavelength;
    return -amplitude * k * k * std::sin(k * t + phase);
  }
};

struct Fold {
  double s_mm, depth_fraction, sigma_front_mm, sigma_back_mm;
  double offset_mm[3], bow_mm[3];  // per crescent: the three crescents of a fold are staggered and bowed
};

struct Frame {
  Eigen::Vector3d centre, tangent, normal, binormal;
};

// Everything drawn from the seed, in a fixed order, plus the tables derived from it.
class PhantomModel {
 public:
  explicit PhantomModel(const PhantomSettings& s) : settings_(s) {
    if (!(s.length_mm > 1.0)) fail("phantom: length_mm = " + std::to_string(s.length_mm) + ": must be > 1");
    if (!(s.min_radius_mm > 0 && s.max_radius_mm >= s.min_radius_mm))
      fail("phantom: need 0 < min_radius_mm <= max_radius_mm");
    if (!(s.fold_spacing_min_mm > 0 && s.fold_spacing_max_mm >= s.fold_spacing_min_mm))
      fail("phantom: need 0 < fold_spacing_min_mm <= fold_spacing_max_mm");
    Rng rng(s.seed);
    draw_curve(rng);
    build_tables();
    draw_radius_profile(rng);
    tenia0_rad_ = rng.uniform(0.0, kCrescent);
    draw_folds(rng);
    draw_polyps(rng);
    noise_seed_ = static_cast<uint64_t>(rng.uniform() * 9007199254740992.0);
    for (PhantomPolyp& p : polyps_) p.apex_mm = wall_point(p.s_mm, p.angle_rad);
  }

  double length() const { return settings_.length_mm; }

  Frame frame(double s) const {
    s = std::clamp(s, 0.0, length());
    const double x = s / kTableStepMm;
    const auto k = std::min(static_cast<std::size_t>(x), normal_table_.size() - 2);
    const double w = x - static_cast<double>(k);
    Frame f;
    const double t = t_of_s(s);
    f.centre = curve(t);
    f.tangent = curve_d1(t).normalized();
    const Eigen::Vector3d n = (1 - w) * normal_table_[k] + w * normal_table_[k + 1];
    f.normal = (n - n.dot(f.tangent) * f.tangent).normalized();
    f.binormal = f.tangent.cross(f.normal);
    return f;
  }

  double base_radius(double s) const {
    double g = 0, total = 0;
    for (const auto& c : radius_waves_) {
      g += c.value(s);
      total += std::abs(c.amplitude);
    }
    const double mid = 0.5 * (settings_.min_radius_mm + settings_.max_radius_mm);
    const double half = 0.5 * (settings_.max_radius_mm - settings_.min_radius_mm);
    return mid + half * g / total;
  }

  // Distance of the wall from the centreline at arc length s and grid angle theta.
  double wall_radius(double s, double theta, const Eigen::Vector3d& base_point) const {
    const double R = base_radius(s);
    const double rel = std::fmod(std::fmod(theta - tenia0_rad_, kTwoPi) + kTwoPi, kTwoPi);
    const int crescent = std::min(2, static_cast<int>(rel / kCrescent));
    const double u = (rel - crescent * kCrescent) / kCrescent;  // 0..1 across the crescent, teniae at 0 and 1
    const double from_tenia_rad = std::min(u, 1.0 - u) * kCrescent;
    // Teniae are ~8 mm wide flat bands: no haustral bulge and no fold on them.
    const double band_rad = 4.0 / R;
    const double off_tenia = smoothstep(band_rad, band_rad + 0.35, from_tenia_rad);

    double r = R * (1.0 + settings_.haustrum_bulge * off_tenia * haustrum_profile(s));
    const double crescent_shape = 0.55 + 0.45 * std::sin(M_PI * u);
    for (const Fold& f : folds_) {
      const double centre = f.s_mm + f.offset_mm[crescent] + f.bow_mm[crescent] * 4.0 * u * (1.0 - u);
      const double d = s - centre;
      const double sigma = d < 0 ? f.sigma_front_mm : f.sigma_back_mm;
      if (std::abs(d) > 5.0 * sigma) continue;
      r -= f.depth_fraction * R * off_tenia * crescent_shape * std::exp(-0.5 * d * d / (sigma * sigma));
    }
    for (const PhantomPolyp& p : polyps_) {
      const double ds = s - p.s_mm, dt = R * wrap_angle(theta - p.angle_rad);
      const double a = 0.5 * p.diameter_mm;
      const double q = (ds * ds + dt * dt) / (a * a);
      if (q < 1.0) r -= p.height_mm * (1.0 - q);
    }
    r += settings_.relief_mm * fbm(base_point / 3.0, 4, noise_seed_);
    return r;
  }

  const std::vector<Fold>& folds() const { return folds_; }
  const std::vector<PhantomPolyp>& polyps() const { return polyps_; }
  double tenia0_rad() const { return tenia0_rad_; }

  Eigen::Vector3d wall_point(double s, double theta) const {
    const Frame f = frame(s);
    const Eigen::Vector3d radial = std::cos(theta) * f.normal + std::sin(theta) * f.binormal;
    const Eigen::Vector3d base = f.centre + base_radius(s) * radial;
    return f.centre + wall_radius(s, theta, base) * radial;
  }

 private:
  // Centreline: z advances, x and y are sums of two low-frequency sinusoids; parameter t is not arc length.
  Eigen::Vector3d curve(double t) const {
    return {wave_sum(x_waves_, t, 0), wave_sum(y_waves_, t, 0), t};
  }
  Eigen::Vector3d curve_d1(double t) const { return {wave_sum(x_waves_, t, 1), wave_sum(y_waves_, t, 1), 1.0}; }
  Eigen::Vector3d curve_d2(double t) const { return {wave_sum(x_waves_, t, 2), wave_sum(y_waves_, t, 2), 0.0}; }
  static double wave_sum(const std::vector<Sinusoid>& w, double t, int derivative) {
    double v = 0;
    for (const auto& c : w) v += derivative == 0 ? c.value(t) : derivative == 1 ? c.d1(t) : c.d2(t);
    return v;
  }

  void draw_curve(Rng& rng) {
    for (auto* waves : {&x_waves_, &y_waves_})
      for (int k = 0; k < 2; ++k)
        waves->push_back({rng.uniform(8.0, 25.0), rng.uniform(140.0, 320.0), rng.uniform(0.0, kTwoPi)});
    // Scale the bends down until the tightest curvature radius is far larger than the widest wall radius.
    const double wall_max_mm = settings_.max_radius_mm * (1.0 + settings_.haustrum_bulge) + 1.0;
    const double kappa_max = 1.0 / (kBendSafety * wall_max_mm);
    for (int iteration = 0; iteration < 8; ++iteration) {
      double kappa = 0;
      for (double t = 0; t <= settings_.length_mm; t += 0.5) {
        const Eigen::Vector3d d1 = curve_d1(t), d2 = curve_d2(t);
        kappa = std::max(kappa, d1.cross(d2).norm() / std::pow(d1.norm(), 3));
      }
      if (kappa <= kappa_max) break;
      const double scale = 0.97 * kappa_max / kappa;
      for (auto* waves : {&x_waves_, &y_waves_})
        for (auto& c : *waves) c.amplitude *= scale;
    }
  }

  // Arc length -> curve parameter, and a rotation-minimising normal every kTableStepMm (double reflection,
  // Wang et al. 2008), so the grid angle means the same thing whatever the ring count.
  void build_tables() {
    const double dt = 0.02;
    t_samples_.push_back(0);
    s_samples_.push_back(0);
    double s = 0;
    for (double t = dt; s < settings_.length_mm; t += dt) {
      s += 0.5 * dt * (curve_d1(t - dt).norm() + curve_d1(t).norm());
      t_samples_.push_back(t);
      s_samples_.push_back(s);
    }
    const auto steps = static_cast<std::size_t>(std::ceil(settings_.length_mm / kTableStepMm));
    Eigen::Vector3d x_prev = curve(0), t_prev = curve_d1(0).normalized();
    Eigen::Vector3d n = Eigen::Vector3d::UnitX() - t_prev.x() * t_prev;
    n.normalize();
    normal_table_.push_back(n);
    for (std::size_t k = 1; k <= steps + 1; ++k) {
      const double tk = t_of_s(std::min(k * kTableStepMm, settings_.length_mm + kTableStepMm));
      const Eigen::Vector3d x = curve(tk), tan = curve_d1(tk).normalized();
      const Eigen::Vector3d v1 = x - x_prev;
      const double c1 = v1.squaredNorm();
      const Eigen::Vector3d n_l = n - (2.0 / c1) * v1.dot(n) * v1;
      const Eigen::Vector3d t_l = t_prev - (2.0 / c1) * v1.dot(t_prev) * v1;
      const Eigen::Vector3d v2 = tan - t_l;
      const double c2 = v2.squaredNorm();
      n = c2 > 1e-20 ? Eigen::Vector3d(n_l - (2.0 / c2) * v2.dot(n_l) * v2) : n_l;
      n = (n - n.dot(tan) * tan).normalized();
      normal_table_.push_back(n);
      x_prev = x;
      t_prev = tan;
    }
  }

  double t_of_s(double s) const {  // extrapolates linearly a little past the end for the last frame entry
    const auto it = std::lower_bound(s_samples_.begin(), s_samples_.end(), s);
    std::size_t k = static_cast<std::size_t>(it - s_samples_.begin());
    k = std::clamp<std::size_t>(k, 1, s_samples_.size() - 1);
    const double w = (s - s_samples_[k - 1]) / (s_samples_[k] - s_samples_[k - 1]);
    return t_samples_[k - 1] + w * (t_samples_[k] - t_samples_[k - 1]);
  }

  void draw_radius_profile(Rng& rng) {
    for (int k = 0; k < 3; ++k)
      radius_waves_.push_back({rng.uniform(0.4, 1.0), rng.uniform(70.0, 200.0), rng.uniform(0.0, kTwoPi)});
  }

  void draw_folds(Rng& rng) {
    for (double s = rng.uniform(6.0, 20.0); s < settings_.length_mm - 4.0;
         s += rng.uniform(settings_.fold_spacing_min_mm, settings_.fold_spacing_max_mm)) {
      Fold f;
      f.s_mm = s;
      f.depth_fraction = rng.uniform(settings_.fold_depth_min, settings_.fold_depth_max);
      f.sigma_front_mm = rng.uniform(1.0, 1.6);
      f.sigma_back_mm = rng.uniform(0.6, 1.0);
      for (int c = 0; c < 3; ++c) {
        f.offset_mm[c] = rng.uniform(-3.0, 3.0);
        f.bow_mm[c] = rng.uniform(-3.0, 3.0);
      }
      folds_.push_back(f);
    }
  }

  // Sessile polyps only: the wall is a radial height field, which cannot hold a stalk's overhang.
  void draw_polyps(Rng& rng) {
    for (int k = 0; k < settings_.polyp_count; ++k) {
      PhantomPolyp p;
      p.diameter_mm = rng.uniform(5.0, 10.0);
      p.height_mm = p.diameter_mm * rng.uniform(0.45, 0.65);
      for (int attempt = 0; attempt < 64; ++attempt) {  // keep it off the folds so it stays a separate bump
        p.s_mm = rng.uniform(0.2, 0.8) * settings_.length_mm;
        bool clear = true;
        for (const Fold& f : folds_) clear = clear && std::abs(f.s_mm - p.s_mm) > 0.5 * p.diameter_mm + 6.0;
        if (clear) break;
      }
      const double crescent = std::floor(3.0 * rng.uniform());  // midway between two teniae, give or take
      p.angle_rad = tenia0_rad_ + (crescent + 0.5) * kCrescent + rng.uniform(-0.3, 0.3);
      polyps_.push_back(p);
    }
  }

  double haustrum_profile(double s) const {  // 0 at each fold, 1 midway between folds
    if (folds_.empty()) return 0.0;
    const double typical = 0.5 * (settings_.fold_spacing_min_mm + settings_.fold_spacing_max_mm);
    double before = folds_.front().s_mm - typical, after = folds_.back().s_mm + typical;
    for (const Fold& f : folds_) {
      if (f.s_mm <= s) before = f.s_mm;
      if (f.s_mm > s) {
        after = f.s_mm;
        break;
      }
    }
    const double phase = std::clamp((s - before) / (after - before), 0.0, 1.0);
    const double v = std::sin(M_PI * phase);
    return v * v;
  }

  PhantomSettings settings_;
  std::vector<Sinusoid> x_waves_, y_waves_, radius_waves_;
  std::vector<double> t_samples_, s_samples_;
  std::vector<Eigen::Vector3d> normal_table_;
  double tenia0_rad_ = 0;
  std::vector<Fold> folds_;
  std::vector<PhantomPolyp> polyps_;
  uint64_t noise_seed_ = 0;
};

}  // namespace

PhantomGrid phantom_grid(const PhantomSettings& s) {
  PhantomGrid g;
  g.rings = s.rings > 0 ? s.rings : std::max(2, static_cast<int>(std::lround(s.length_mm / kRingSpacingMm)) + 1);
  g.segments_around = s.segments_around > 0 ? s.segments_around : kDefaultSegments;
  if (g.rings < 2 || g.segments_around < 3)
    fail("phantom: need rings >= 2 and segments_around >= 3 (got " + std::to_string(g.rings) + ", " +
         std::to_string(g.segments_around) + ")");
  return g;
}

PhantomFeatures phantom_features(const PhantomSettings& s) {
  const PhantomModel m(s);
  PhantomFeatures f;
  for (const Fold& fold : m.folds()) f.fold_s_mm.push_back(fold.s_mm);
  for (int k = 0; k < 3; ++k) f.tenia_angle_rad.push_back(m.tenia0_rad() + k * kCrescent);
  f.polyps = m.polyps();
  return f;
}

Mesh make_colon_phantom(const PhantomSettings& s) {
  const PhantomGrid g = phantom_grid(s);
  const PhantomModel m(s);
  Mesh mesh;
  mesh.vertices_mm.resize(static_cast<std::size_t>(g.rings) * g.segments_around);
  std::vector<double> cos_theta(g.segments_around), sin_theta(g.segments_around);
  for (int j = 0; j < g.segments_around; ++j) {
    cos_theta[j] = std::cos(kTwoPi * j / g.segments_around);
    sin_theta[j] = std::sin(kTwoPi * j / g.segments_around);
  }
#pragma omp parallel for schedule(static)
  for (int i = 0; i < g.rings; ++i) {
    const double s_mm = m.length() * i / (g.rings - 1);
    const Frame f = m.frame(s_mm);
    const double R = m.base_radius(s_mm);
    for (int j = 0; j < g.segments_around; ++j) {
      const Eigen::Vector3d radial = cos_theta[j] * f.normal + sin_theta[j] * f.binormal;
      const double r = m.wall_radius(s_mm, kTwoPi * j / g.segments_around, f.centre + R * radial);
      mesh.vertices_mm[static_cast<std::size_t>(i) * g.segments_around + j] = (f.centre + r * radial).cast<float>();
    }
  }
  // Going round a ring (j+1) then along (i+1) is outward-facing by the right-hand rule, so each quad is split
  // into triangles listed the other way round, which face the centreline.
  mesh.faces.reserve(static_cast<std::size_t>(g.rings - 1) * g.segments_around * 2);
  for (int i = 0; i + 1 < g.rings; ++i)
    for (int j = 0; j < g.segments_around; ++j) {
      const int jn = (j + 1) % g.segments_around;
      const int v00 = i * g.segments_around + j, v01 = i * g.segments_around + jn;
      const int v10 = v00 + g.segments_around, v11 = v01 + g.segments_around;
      mesh.faces.emplace_back(v00, v10, v01);
      mesh.faces.emplace_back(v01, v10, v11);
    }
  return mesh;
}

std::vector<Eigen::Vector3d> phantom_centerline(const PhantomSettings& s) {
  const PhantomModel m(s);
  const int intervals = std::max(1, static_cast<int>(std::lround(s.length_mm)));
  std::vector<Eigen::Vector3d> points;
  points.reserve(intervals + 1);
  for (int k = 0; k <= intervals; ++k) points.push_back(m.frame(m.length() * k / intervals).centre);
  return points;
}

}  // namespace c3reg::synth
