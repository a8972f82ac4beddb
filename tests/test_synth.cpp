// Synthetic geometry: the procedural colon phantom and its texture, centreline estimation, and camera
// trajectories inside the lumen.
#include <catch2/catch.hpp>

#include "test_helpers.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>

#include "c3reg/error.h"
#include "c3reg/mesh.h"
#include "c3reg/stage_schedule.h"
#include "c3reg/synth/centerline.h"
#include "c3reg/synth/phantom.h"
#include "c3reg/synth/sequence.h"
#include "c3reg/synth/trajectory.h"

using namespace c3reg::synth;
using Eigen::Vector3d;

namespace {

// The default phantom is used by several cases; build it once.
const c3reg::Mesh& default_phantom() {
  static const c3reg::Mesh mesh = [] {
    const auto t0 = std::chrono::steady_clock::now();
    c3reg::Mesh m = make_colon_phantom(PhantomSettings{});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("default phantom: %zu triangles, %zu vertices, generated in %.3f s\n", m.triangle_count(),
                m.vertices_mm.size(), seconds);
    return m;
  }();
  return mesh;
}

const std::vector<Vector3d>& default_centerline() {
  static const std::vector<Vector3d> line = phantom_centerline(PhantomSettings{});
  return line;
}

// Point of the polyline at arc length s (the phantom's centreline is evenly spaced by arc length).
Vector3d centre_at(const std::vector<Vector3d>& line, double length_mm, double s) {
  const double x = s / length_mm * static_cast<double>(line.size() - 1);
  const auto k = std::min(static_cast<std::size_t>(x), line.size() - 2);
  const double w = x - static_cast<double>(k);
  return (1 - w) * line[k] + w * line[k + 1];
}

double distance_to_polyline(const Vector3d& p, const std::vector<Vector3d>& line) {
  return mean_distance_to_polyline({p}, line);
}

}  // namespace

TEST_CASE("phantom: default has 300k-600k triangles on a ring-major grid", "[synth]") {
  const c3reg::Mesh& mesh = default_phantom();
  const PhantomGrid grid = phantom_grid(PhantomSettings{});
  CHECK(mesh.triangle_count() >= 300000);
  CHECK(mesh.triangle_count() <= 600000);
  CHECK(mesh.vertices_mm.size() == static_cast<std::size_t>(grid.rings) * grid.segments_around);
  CHECK(mesh.triangle_count() == 2u * (grid.rings - 1) * grid.segments_around);
  CHECK(mesh.vertex_colors.empty());
  bool indices_valid = true;
  for (const auto& f : mesh.faces)
    indices_valid = indices_valid && f.minCoeff() >= 0 && f.maxCoeff() < static_cast<int>(mesh.vertices_mm.size());
  CHECK(indices_valid);
  const auto& line = default_centerline();
  CHECK(line.size() == 151);
  CHECK(polyline_length(line) == Approx(150.0).epsilon(1e-3));
}

TEST_CASE("phantom: deterministic for a seed, different for another", "[synth]") {
  PhantomSettings s;
  s.length_mm = 40;
  s.seed = 7;
  const c3reg::Mesh a = make_colon_phantom(s), b = make_colon_phantom(s);
  s.seed = 8;
  const c3reg::Mesh c = make_colon_phantom(s);
  REQUIRE(a.vertices_mm.size() == b.vertices_mm.size());
  REQUIRE(a.vertices_mm.size() == c.vertices_mm.size());
  bool identical = true;
  double largest_difference = 0;
  for (std::size_t i = 0; i < a.vertices_mm.size(); ++i) {
    identical = identical && a.vertices_mm[i] == b.vertices_mm[i];
    largest_difference = std::max(largest_difference, double((a.vertices_mm[i] - c.vertices_mm[i]).norm()));
  }
  CHECK(identical);
  CHECK(largest_difference > 1.0);
  CHECK(a.faces == b.faces);
}

TEST_CASE("phantom: wall stays 8-32 mm from the centreline and faces point into the lumen", "[synth]") {
  const c3reg::Mesh& mesh = default_phantom();
  const auto& line = default_centerline();
  const PhantomGrid grid = phantom_grid(PhantomSettings{});
  double r_min = 1e9, r_max = 0;
  for (int i = 0; i < grid.rings; ++i) {
    const Vector3d c = centre_at(line, 150.0, 150.0 * i / (grid.rings - 1));
    for (int j = 0; j < grid.segments_around; ++j) {
      const double r = (mesh.vertices_mm[i * grid.segments_around + j].cast<double>() - c).norm();
      r_min = std::min(r_min, r);
      r_max = std::max(r_max, r);
    }
  }
  INFO("wall radius range " << r_min << " - " << r_max << " mm");
  // Fold crests reach a third of the way in (a fold must occlude the wall behind it to give a depth edge), so the
  // crest of a fold in the narrowest part comes to about 9 mm of the centreline.
  CHECK(r_min >= 8.0);
  CHECK(r_max <= 32.0);
  CHECK(r_max - r_min > 10.0);  // the radius does vary along the length

  std::size_t outward = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const auto& face = mesh.faces[f];
    const Vector3d a = mesh.vertices_mm[face[0]].cast<double>(), b = mesh.vertices_mm[face[1]].cast<double>(),
                   c = mesh.vertices_mm[face[2]].cast<double>();
    const int ring = face[0] / grid.segments_around;
    const Vector3d centre = centre_at(line, 150.0, 150.0 * (ring + 0.5) / (grid.rings - 1));
    if ((b - a).cross(c - a).dot(centre - (a + b + c) / 3.0) <= 0) ++outward;
  }
  CHECK(outward == 0);
}

TEST_CASE("phantom: folds are three crescents, interrupted at teniae 120 degrees apart", "[synth]") {
  const c3reg::Mesh& mesh = default_phantom();
  const PhantomGrid grid = phantom_grid(PhantomSettings{});
  const auto& line = default_centerline();
  const int S = grid.segments_around;
  // Along each grid column, how sharply the wall radius bends over ~2 mm (a second difference, blind to the
  // slow change of the base radius): folds make it large, a tenia small.
  const int lag = 6;
  std::vector<double> roughness(S, 0.0);
  for (int j = 0; j < S; ++j) {
    auto radius = [&](int ring) {
      const Vector3d c = centre_at(line, 150.0, 150.0 * ring / (grid.rings - 1));
      return (mesh.vertices_mm[ring * S + j].cast<double>() - c).norm();
    };
    for (int i = lag; i + lag < grid.rings; ++i) roughness[j] += std::abs(radius(i + lag) - 2 * radius(i) + radius(i - lag));
  }
  const int j0 = static_cast<int>(std::min_element(roughness.begin(), roughness.end()) - roughness.begin());
  std::vector<double> sorted(roughness);
  std::sort(sorted.begin(), sorted.end());
  const double median = sorted[S / 2];
  INFO("roughness: min " << sorted.front() << " median " << median << " max " << sorted.back());
  CHECK(sorted.back() > 3.0 * sorted.front());
  for (int k = 1; k < 3; ++k) {  // the other two teniae, give or take a column
    double best = 1e18;
    for (int dj = -3; dj <= 3; ++dj) best = std::min(best, roughness[((j0 + k * S / 3 + dj) % S + S) % S]);
    CHECK(best < 0.5 * median);
  }
  // Halfway between teniae the folds are at their deepest.
  CHECK(roughness[(j0 + S / 6) % S] > median);
  // And the declared tenia angles are where the columns are smooth.
  const PhantomFeatures features = phantom_features(PhantomSettings{});
  REQUIRE(features.tenia_angle_rad.size() == 3);
  REQUIRE(features.fold_s_mm.size() >= 4);
  for (double angle : features.tenia_angle_rad) {
    const int j = static_cast<int>(std::lround(angle / (2 * M_PI) * S)) % S;
    CHECK(roughness[j] < 0.5 * median);
  }
}

TEST_CASE("phantom: a polyp 5-10 mm across reaches into the lumen", "[synth]") {
  const PhantomFeatures features = phantom_features(PhantomSettings{});
  REQUIRE(!features.polyps.empty());
  const c3reg::Mesh& mesh = default_phantom();
  const PhantomGrid grid = phantom_grid(PhantomSettings{});
  const auto& line = default_centerline();
  for (const PhantomPolyp& p : features.polyps) {
    CHECK(p.diameter_mm >= 5.0);
    CHECK(p.diameter_mm <= 10.0);
    const int ring = static_cast<int>(std::lround(p.s_mm / 150.0 * (grid.rings - 1)));
    const Vector3d c = centre_at(line, 150.0, 150.0 * ring / (grid.rings - 1));
    std::vector<double> r;
    for (int j = 0; j < grid.segments_around; ++j)
      r.push_back((mesh.vertices_mm[ring * grid.segments_around + j].cast<double>() - c).norm());
    std::sort(r.begin(), r.end());
    CHECK((p.apex_mm - c).norm() < r[r.size() / 2] - 2.0);  // well inside the ring's typical wall
    CHECK(r.front() < r[r.size() / 2] - 2.0);              // and the mesh has it
  }
}

TEST_CASE("texture: named variants, linear RGB in [0,1], unknown names refused", "[synth]") {
  const auto& names = colon_texture_names();
  REQUIRE(names.size() >= 4);
  CHECK(std::find(names.begin(), names.end(), "heldout") != names.end());
  std::vector<Eigen::Vector3d> means;
  for (const auto& name : names) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero(), lo = Eigen::Vector3d::Ones(), hi = Eigen::Vector3d::Zero();
    const int n = 2000;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3f p(std::fmod(k * 7.31f, 90.f), std::fmod(k * 3.17f, 60.f), std::fmod(k * 1.13f, 150.f));
      const Eigen::Vector3d rgb = colon_texture(p, name).cast<double>();
      REQUIRE(rgb.minCoeff() >= 0.0);
      REQUIRE(rgb.maxCoeff() <= 1.0);
      mean += rgb / n;
      lo = lo.cwiseMin(rgb);
      hi = hi.cwiseMax(rgb);
    }
    CHECK(mean.x() > mean.y());  // reddish
    CHECK(mean.x() > mean.z());
    CHECK((hi - lo).maxCoeff() > 0.2);  // it has vessels and blotches, not a flat colour
    means.push_back(mean);
  }
  for (std::size_t a = 0; a < means.size(); ++a)
    for (std::size_t b = a + 1; b < means.size(); ++b) CHECK((means[a] - means[b]).norm() > 0.02);
  try {
    colon_texture(Eigen::Vector3f::Zero(), "mucosa_z");
    FAIL("an unknown texture was accepted");
  } catch (const c3reg::Error& e) {
    const std::string message = e.what();
    CHECK(message.find("mucosa_z") != std::string::npos);
    for (const auto& name : names) CHECK(message.find(name) != std::string::npos);
  }
}

TEST_CASE("centerline: resample_polyline keeps both ends and spaces evenly", "[synth]") {
  const std::vector<Vector3d> line = {Vector3d(0, 0, 0), Vector3d(4, 0, 0), Vector3d(4, 6, 0)};  // length 10
  const auto r = resample_polyline(line, 3.0);  // round(10 / 3) = 3 intervals of 10/3
  REQUIRE(r.size() == 4);
  CHECK((r[0] - Vector3d(0, 0, 0)).norm() < 1e-12);
  CHECK((r[1] - Vector3d(10.0 / 3, 0, 0)).norm() < 1e-12);
  CHECK((r[2] - Vector3d(4, 20.0 / 3 - 4, 0)).norm() < 1e-12);
  CHECK((r[3] - Vector3d(4, 6, 0)).norm() < 1e-12);
  CHECK_THROWS_AS(resample_polyline(line, 0.0), c3reg::Error);
}

TEST_CASE("centerline: read_centerline names the file and line of a malformed line", "[synth]") {
  const std::string path = c3reg_test::scratch_dir("synth") + "/centerline.txt";
  {
    std::ofstream out(path);
    out << "# x y z\n1 2 3\n4 5 6\n";
  }
  const auto ok = read_centerline(path);
  REQUIRE(ok.size() == 2);
  CHECK(ok[1] == Vector3d(4, 5, 6));
  {
    std::ofstream out(path);
    out << "1 2 3\n4 5 six\n7 8 9\n";
  }
  try {
    read_centerline(path);
    FAIL("a malformed line was accepted");
  } catch (const c3reg::Error& e) {
    CHECK(std::string(e.what()).find(path + ":2") != std::string::npos);
  }
  {
    std::ofstream out(path);
    out << "1 2 3 4\n";
  }
  CHECK_THROWS_AS(read_centerline(path), c3reg::Error);
  std::remove(path.c_str());
  CHECK_THROWS_AS(read_centerline(path), c3reg::Error);
}

TEST_CASE("centerline: estimate on the phantom is within 2 mm of the true one", "[synth]") {
  const auto estimate = estimate_centerline(default_phantom(), 1.0);
  const auto& truth = default_centerline();
  const double to_truth = mean_distance_to_polyline(estimate, truth);
  const double from_truth = mean_distance_to_polyline(truth, estimate);
  std::printf("phantom centreline estimate: mean distance %.3f mm (truth to estimate %.3f mm)\n", to_truth,
              from_truth);
  CHECK(to_truth < 2.0);
  CHECK(from_truth < 2.0);
  CHECK(polyline_length(estimate) == Approx(150.0).margin(5.0));
}

TEST_CASE("centerline: estimate on the GCA transverse colon (real CT) follows its midline path", "[synth]") {
  const std::string data = std::string(C3REG_SHARED_DATA_DIR) + "/gca-colon";
  const std::string mesh_path = data + "/transverse.obj";
  const std::string path_path = data + "/transverse_centerline.txt";
  INFO("the data folder (configure with -DC3REG_SHARED_DATA_DIR=... when it is not data/ in the source tree): "
       << data);
  REQUIRE(std::ifstream(mesh_path));
  REQUIRE(std::ifstream(path_path));
  const c3reg::Mesh mesh = c3reg::load_obj(mesh_path);
  const auto reference = read_centerline(path_path);
  const auto estimate = estimate_centerline(mesh, 1.0);
  const double to_reference = mean_distance_to_polyline(estimate, reference);
  const auto radius = estimate_lumen_radius(mesh, estimate);
  std::vector<double> sorted(radius);
  std::sort(sorted.begin(), sorted.end());
  std::printf("GCA transverse colon: estimate %.0f mm long (reference path %.0f mm, which runs past the mesh's open "
              "ends), mean distance to the reference %.1f mm, median lumen radius %.1f mm\n",
              polyline_length(estimate), polyline_length(reference), to_reference, sorted[sorted.size() / 2]);
  // The reference is not a section-centroid path (it sits ~8 mm from its own sections' centroids), so only a
  // loose bound: well within the lumen radius.
  CHECK(to_reference < 0.5 * sorted[sorted.size() / 2]);
  CHECK(polyline_length(estimate) > 0.5 * polyline_length(reference));
}

TEST_CASE("lumen radius: a plain cylinder gives its radius", "[synth]") {
  c3reg::Mesh cylinder;
  const int rings = 50, around = 64;
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < around; ++j)
      cylinder.vertices_mm.emplace_back(12.f * std::cos(2 * M_PI * j / around), 12.f * std::sin(2 * M_PI * j / around),
                                        float(i));
  std::vector<Vector3d> axis;  // one point per ring, so every vertex is exactly 12 mm from its nearest point
  for (int k = 0; k < rings; ++k) axis.emplace_back(0, 0, k);
  for (double r : estimate_lumen_radius(cylinder, axis)) CHECK(r == Approx(12.0).margin(1e-4));
}

namespace {

double min_distance_to_vertices(const Vector3d& p, const c3reg::Mesh& mesh) {
  double best = 1e18;
  const Eigen::Vector3f q = p.cast<float>();
  for (const auto& v : mesh.vertices_mm) best = std::min(best, double((v - q).squaredNorm()));
  return std::sqrt(best);
}

double angle_deg(const Vector3d& a, const Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180.0 / M_PI;
}

}  // namespace

TEST_CASE("trajectory: all three kinds stay well inside the phantom's lumen", "[synth]") {
  const c3reg::Mesh& mesh = default_phantom();
  const auto& line = default_centerline();
  const auto radius = estimate_lumen_radius(mesh, line);
  std::vector<double> times;
  for (int k = 0; k <= 50; ++k) times.push_back(0.25 * k);  // 12.5 s at 10 mm/s from 10 mm: up to 135 mm
  TrajectorySettings settings;
  for (TrajectoryType type : {TrajectoryType::Simple, TrajectoryType::Moderate, TrajectoryType::Complex}) {
    const auto poses = make_trajectory(line, radius, type, times, settings);
    REQUIRE(poses.size() == times.size());
    double clearance = 1e18, offset_max = 0;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Vector3d p = poses[k].translation();
      clearance = std::min(clearance, min_distance_to_vertices(p, mesh));
      offset_max = std::max(offset_max, distance_to_polyline(p, line));
      REQUIRE(poses[k].linear().determinant() == Approx(1.0).margin(1e-9));
    }
    INFO("type " << int(type) << ": clearance " << clearance << " mm, largest offset " << offset_max << " mm");
    CHECK(clearance > 4.0);
    if (type == TrajectoryType::Simple) CHECK(offset_max < 1e-6);
    else CHECK(offset_max > 2.0);  // it does orbit
    // Advancing at the set speed: 10 mm/s for 12.5 s.
    CHECK((poses.back().translation() - poses.front().translation()).norm() == Approx(125.0).margin(12.0));
  }
}

TEST_CASE("trajectory: simple keeps its orientation, moderate follows the lumen, complex pitches and yaws",
          "[synth]") {
  const auto& line = default_centerline();
  const std::vector<double> radius(line.size(), 20.0);
  std::vector<double> times;
  for (int k = 0; k <= 100; ++k) times.push_back(0.1 * k);
  TrajectorySettings settings;
  settings.pitch_yaw_amplitude_deg = 10;
  const auto simple = make_trajectory(line, radius, TrajectoryType::Simple, times, settings);
  const auto moderate = make_trajectory(line, radius, TrajectoryType::Moderate, times, settings);
  const auto complex = make_trajectory(line, radius, TrajectoryType::Complex, times, settings);
  double simple_change = 0, moderate_off_axis = 0, complex_off_axis = 0, complex_roll = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    simple_change = std::max(simple_change, (simple[k].linear() - simple[0].linear()).norm());
    // The lumen direction at the camera's arc length (10 mm + 10 mm/s * t along a 1-mm-spaced line).
    const double s = 10.0 + 10.0 * times[k];
    const Vector3d tangent = centre_at(line, 150.0, s + 1.0) - centre_at(line, 150.0, s - 1.0);
    moderate_off_axis = std::max(moderate_off_axis, angle_deg(moderate[k].linear().col(2), tangent));
    complex_off_axis = std::max(complex_off_axis, angle_deg(complex[k].linear().col(2), tangent));
    // Pitch and yaw only: relative to the moderate camera, the complex one barely rolls about its z axis.
    const Eigen::Matrix3d relative = moderate[k].linear().transpose() * complex[k].linear();
    complex_roll = std::max(complex_roll, std::abs(std::atan2(relative(1, 0), relative(1, 1))) * 180 / M_PI);
  }
  CHECK(simple_change < 1e-12);
  CHECK(moderate_off_axis < 2.0);
  CHECK(complex_off_axis > 5.0);
  CHECK(complex_off_axis < 16.0);
  CHECK(complex_roll < 2.0);
  // Positions of moderate and complex are the same helix; only orientation differs.
  for (std::size_t k = 0; k < times.size(); ++k)
    CHECK((moderate[k].translation() - complex[k].translation()).norm() < 1e-9);
  // A pose depends on its time alone, not on the other times asked for.
  const auto single = make_trajectory(line, radius, TrajectoryType::Complex, {times[37]}, settings);
  CHECK((single[0].matrix() - complex[37].matrix()).norm() < 1e-12);
  // A different seed moves the helix phase.
  settings.seed = 2;
  const auto other = make_trajectory(line, radius, TrajectoryType::Moderate, times, settings);
  CHECK((other[0].translation() - moderate[0].translation()).norm() > 0.1);
}

TEST_CASE("trajectory: refuses times that leave the centreline and mismatched radii", "[synth]") {
  const auto& line = default_centerline();
  const std::vector<double> radius(line.size(), 20.0);
  TrajectorySettings settings;  // 10 mm + 10 mm/s * t must stay within 150 mm
  CHECK_NOTHROW(make_trajectory(line, radius, TrajectoryType::Simple, {0.0, 13.9}, settings));
  CHECK_THROWS_AS(make_trajectory(line, radius, TrajectoryType::Simple, {14.5}, settings), c3reg::Error);
  CHECK_THROWS_AS(make_trajectory(line, radius, TrajectoryType::Simple, {-1.5}, settings), c3reg::Error);
  CHECK_THROWS_AS(make_trajectory(line, std::vector<double>(3, 20.0), TrajectoryType::Simple, {0.0}, settings),
                  c3reg::Error);
  const std::vector<double> narrow(line.size(), 5.0);  // 0.7 * 5 mm - 4 mm < 0: no room for the camera
  CHECK_THROWS_AS(make_trajectory(line, narrow, TrajectoryType::Moderate, {0.0}, settings), c3reg::Error);
}

TEST_CASE("sequence config: stage images about 169, 338 and 675 px wide whatever the resolution", "[synth]") {
  using c3reg::stage_scales_for_width;
  CHECK(stage_scales_for_width(1350) == std::vector<double>{0.125, 0.25, 0.5});  // the paper's recordings
  CHECK(stage_scales_for_width(675) == std::vector<double>{0.25, 0.5, 1.0});
  const std::vector<double> quarter = stage_scales_for_width(338);  // 337.5 / 338 is within 5 % of 1
  REQUIRE(quarter.size() == 2);
  CHECK(quarter[0] == Approx(168.75 / 338));
  CHECK(quarter[1] == 1.0);
  CHECK(stage_scales_for_width(160) == std::vector<double>{1.0});  // never above full resolution
}
