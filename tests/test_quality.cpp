// The quality report of a registration: mTRE and the error in the registration's own parameters (closed forms),
// the jackknife arithmetic on losses whose answer is known, the verdict's findings, the synthetic start drawn
// about the seen region, and a registration that reports all of it, recentres a stage that ends at a face, and
// whose verdict names a face it could not leave.
#include <yaml-cpp/yaml.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <regex>

#include "c3reg/quality/registration_error.h"
#include "c3reg/quality/uncertainty.h"
#include "c3reg/quality/verdict.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"
#include "depth_losses.h"
#include "edge_ncc_loss.h"
#include "edge_product_loss.h"
#include "test_fixture_sequence.h"

using Catch::Matchers::Contains;

namespace {

c3reg::Mesh cube_mesh(double half_mm) {
  c3reg::Mesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices_mm.emplace_back((i & 1 ? 1 : -1) * half_mm, (i & 2 ? 1 : -1) * half_mm, (i & 4 ? 1 : -1) * half_mm);
  m.faces.emplace_back(0, 1, 2);
  return m;
}

// The number after "KEY: " in a command's output; the test fails when it is missing.
double field(const std::string& text, const std::string& key) {
  std::smatch m;
  INFO(text);
  REQUIRE(std::regex_search(text, m, std::regex("(^|\n)" + key + ": ([-0-9.eE+]+|true|false)")));
  const std::string v = m[2];
  return v == "true" ? 1 : v == "false" ? 0 : std::stod(v);
}

}  // namespace

TEST_CASE("mTRE: a translation moves every vertex by its length, a rotation by 2 r sin(θ/2)", "[quality]") {
  const c3reg::Mesh cube = cube_mesh(10);
  c3reg::TransformParams p_gt;
  p_gt << 0.3, -0.2, 0.1, 100, -50, 500;  // far from the origin, as a CT mesh
  const Eigen::Isometry3d T_gt = c3reg::transform_from_params(p_gt);
  const Eigen::Isometry3d T_shift = T_gt * Eigen::Translation3d(1, 2, 2);
  auto d = c3reg::mesh_displacement(cube, T_gt, T_shift);
  CHECK(d.mean_mm == Approx(3).epsilon(1e-12));
  CHECK(d.max_mm == Approx(3).epsilon(1e-12));
  // 10° about the model's z axis: every corner is √200 mm from that axis.
  const double theta = 10 * M_PI / 180;
  const Eigen::Isometry3d T_rot = T_gt * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ());
  d = c3reg::mesh_displacement(cube, T_gt, T_rot);
  CHECK(d.mean_mm == Approx(2 * std::sqrt(200.0) * std::sin(theta / 2)).epsilon(1e-9));
  CHECK(d.rms_mm == Approx(d.mean_mm).epsilon(1e-9));
  // Equation 8 reads the same rotation as a large translation when the model's origin is far away; mTRE does not.
  const Eigen::Isometry3d T_far = Eigen::Translation3d(0, 0, 500) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitX()) *
                                  Eigen::Translation3d(0, 0, -500);
  CHECK(c3reg::transform_error(Eigen::Isometry3d(Eigen::Translation3d(0, 0, -500)),
                               Eigen::Isometry3d(Eigen::Translation3d(0, 0, -500)) * T_far).translation_mm > 80);
}

TEST_CASE("pivot_params_error inverts the registration's parametrization about a pivot", "[quality]") {
  c3reg::TransformParams p_final, delta;
  p_final << 0.4, 0.1, -0.3, 10, 20, 480;
  delta << 0.002, -0.004, 0.003, 0.2, -0.1, 0.35;
  const Eigen::Vector3d pivot(30, -40, 520);
  const Eigen::Isometry3d T_final = c3reg::transform_from_params(p_final);
  const Eigen::Translation3d P(pivot);
  const Eigen::Isometry3d T_gt = T_final * P * c3reg::transform_from_params(delta) * P.inverse();
  const c3reg::TransformParams back = c3reg::pivot_params_error(T_gt, T_final, pivot);
  for (int i = 0; i < 6; ++i) CHECK(back[i] == Approx(delta[i]).margin(1e-12));
}

TEST_CASE("jackknife: on quadratic block losses it gives the spread of the exact leave-one-out minima", "[quality]") {
  // Keyframe k's loss is the mean over its B blocks of ½(θ−θ_kb)ᵀA(θ−θ_kb); left without block b, the mean over
  // the others. Central differences and Newton steps are exact on quadratics, so the estimate must equal the
  // jackknife of the exact minima.
  const int K = 3, B = 5;
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Random();
  const c3reg::Matrix6d A = M * M.transpose() + 6 * c3reg::Matrix6d::Identity();
  std::vector<std::vector<c3reg::TransformParams>> theta(K, std::vector<c3reg::TransformParams>(B));
  std::srand(3);
  for (auto& row : theta)
    for (auto& t : row) t = 0.01 * c3reg::TransformParams::Random();
  auto block_loss = [&](const c3reg::TransformParams& x, int k, int b) {
    const c3reg::TransformParams d = x - theta[k][b];
    return 0.5 * d.dot(A * d);
  };
  c3reg::TransformParams h = c3reg::TransformParams::Constant(0.003);
  const auto points = c3reg::uncertainty_stencil(h);
  REQUIRE(points.size() == 73);
  std::vector<std::vector<double>> full(points.size(), std::vector<double>(K));
  std::vector<std::vector<std::vector<double>>> tile(13, std::vector<std::vector<double>>(K, std::vector<double>(B)));
  for (std::size_t p = 0; p < points.size(); ++p)
    for (int k = 0; k < K; ++k) {
      double sum = 0;
      for (int b = 0; b < B; ++b) sum += block_loss(points[p], k, b);
      full[p][k] = sum / B;
      if (p < 13)
        for (int b = 0; b < B; ++b) tile[p][k][b] = (sum - block_loss(points[p], k, b)) / (B - 1);
    }
  c3reg::UncertaintyEstimate u;
  c3reg::jackknife_from_losses(full, tile, h, &u);
  REQUIRE(u.positive_definite);
  CHECK((u.hessian - A).norm() < 1e-6 * A.norm());
  // The exact minima: block (k, b) out weights keyframe k's other blocks 1/(K(B−1)) and the rest 1/(KB).
  std::vector<c3reg::TransformParams> minima;
  c3reg::TransformParams all = c3reg::TransformParams::Zero();
  for (int k = 0; k < K; ++k)
    for (int b = 0; b < B; ++b) all += theta[k][b] / (K * B);
  for (int k = 0; k < K; ++k)
    for (int b = 0; b < B; ++b) {
      c3reg::TransformParams m = c3reg::TransformParams::Zero();
      for (int j = 0; j < K; ++j)
        for (int c = 0; c < B; ++c)
          if (j != k) m += theta[j][c] / (K * B);
          else if (c != b) m += theta[j][c] / (K * (B - 1));
      minima.push_back(m);
    }
  c3reg::TransformParams mean = c3reg::TransformParams::Zero();
  for (const auto& m : minima) mean += m / minima.size();
  c3reg::Matrix6d cov = c3reg::Matrix6d::Zero();
  for (const auto& m : minima) cov += (m - mean) * (m - mean).transpose();
  cov *= double(minima.size() - 1) / minima.size();
  CHECK(u.blocks == K * B);
  CHECK((u.covariance_tiles - cov).norm() < 1e-6 * cov.norm());
  // Between keyframes: keyframe k's loss is ½(θ−θ_k)ᵀA(θ−θ_k) + c with θ_k the mean of its blocks' minima, so
  // s² = Σ (θ_k − θ̂)ᵀA(θ_k − θ̂) / (6K − 6) and the covariance is s²(K·A)⁻¹.
  double residual = 0;
  for (int k = 0; k < K; ++k) {
    c3reg::TransformParams theta_k = c3reg::TransformParams::Zero();
    for (int b = 0; b < B; ++b) theta_k += theta[k][b] / B;
    residual += (theta_k - all).dot(A * (theta_k - all));
  }
  const c3reg::Matrix6d cov_keyframes = residual / (6 * K - 6) * (K * A).inverse();
  CHECK(u.keyframe_dof == 6 * K - 6);
  CHECK((u.covariance_keyframes - cov_keyframes).norm() < 1e-6 * cov_keyframes.norm());
  CHECK((u.covariance - cov - cov_keyframes).norm() < 1e-6 * (cov + cov_keyframes).norm());
  // The Newton step from the stencil's centre (θ = 0) lands on the minimum of the whole loss.
  CHECK((u.newton_step - all).norm() < 1e-8);
}

TEST_CASE("jackknife: a loss with no curvature along one parameter is not at a minimum", "[quality]") {
  c3reg::TransformParams h = c3reg::TransformParams::Constant(0.01);
  const auto points = c3reg::uncertainty_stencil(h);
  std::vector<std::vector<double>> full(points.size(), std::vector<double>(1));
  std::vector<std::vector<std::vector<double>>> tile(13, std::vector<std::vector<double>>(1, std::vector<double>(4)));
  for (std::size_t p = 0; p < points.size(); ++p) {
    const c3reg::TransformParams& x = points[p];
    full[p][0] = x.head<5>().squaredNorm();  // tz does not matter
    if (p < 13)
      for (int b = 0; b < 4; ++b) tile[p][0][b] = full[p][0] + 0.001 * b * x[0];
  }
  c3reg::UncertaintyEstimate u;
  c3reg::jackknife_from_losses(full, tile, h, &u);
  CHECK_FALSE(u.positive_definite);
  CHECK(std::isinf(u.sigma[5]));
}

TEST_CASE("uncertainty: the edge error is the config's, else the loss's calibrated one, else the default",
          "[quality]") {
  const c3reg::DepthGcLoss gc(100);
  const c3reg::EdgeProductLoss product;
  const c3reg::EdgeNccLoss ncc;  // not calibrated
  CHECK(c3reg::choose_edge_error_px(0.35, gc, "depth_gc").px == 0.35);
  CHECK(c3reg::choose_edge_error_px(0.35, gc, "depth_gc").from == "config");
  CHECK(c3reg::choose_edge_error_px(0, gc, "depth_gc").px == gc.calibrated_edge_error_px());
  CHECK(c3reg::choose_edge_error_px(0, gc, "depth_gc").from == "loss 'depth_gc' (calibrated)");
  CHECK(c3reg::choose_edge_error_px(0, product, "edge_product").from == "loss 'edge_product' (calibrated)");
  CHECK(ncc.calibrated_edge_error_px() == 0);
  CHECK(c3reg::choose_edge_error_px(0, ncc, "edge_ncc").px == c3reg::kDefaultEdgeErrorPx);
  CHECK_THAT(c3reg::choose_edge_error_px(0, ncc, "edge_ncc").from, Contains("not calibrated"));
}

TEST_CASE("verdict: converged only when nothing is wrong, and each problem is named", "[quality]") {
  c3reg::RegistrationSettings reg;
  c3reg::QualitySettings q;
  c3reg::StageOutcome good{1, 0.25, 337, 270, c3reg::TransformParams::Constant(0.2), 0, "sigma_tolerance"};
  c3reg::UncertaintyEstimate u;
  u.positive_definite = true;
  u.sigma << 0.0005, 0.0005, 0.0005, 0.02, 0.02, 0.02;  // 0.03 deg, 0.02 mm
  u.roll_sigma_rad = 0.0005;
  c3reg::Verdict v = c3reg::judge_registration({good}, &u, nullptr, 0.9, 0.5, reg, q);
  CHECK(v.status == "converged");
  CHECK(v.findings.empty());

  c3reg::StageOutcome face = good;
  face.best_unit[5] = -0.99;
  face.width_px = 17;
  face.height_px = 13;
  c3reg::UncertaintyEstimate weak = u;
  weak.sigma[2] = 0.01;          // 0.57 deg: 3σ = 1.7 deg
  weak.roll_sigma_rad = 0.01;
  v = c3reg::judge_registration({face}, &weak, nullptr, 0.5, 0.6, reg, q);
  CHECK(v.status == "check");
  std::string all;
  for (const auto& f : v.findings) all += f.kind + ": " + f.text + "\n";
  INFO(all);
  CHECK_THAT(all, Contains("at_face: stage 1 ended at a face of its search box (tz-)"));
  CHECK_THAT(all, Contains("small_image: stage 1 ran on 17x13 px"));
  CHECK_THAT(all, Contains("worse_than_start"));
  CHECK_THAT(all, !Contains("budget"));

  c3reg::StageOutcome capped = good;
  capped.stop_reason = "max_generations";
  v = c3reg::judge_registration({good, capped}, &u, nullptr, 0.9, 0.5, reg, q);
  REQUIRE(v.findings.size() == 1);
  CHECK(v.findings[0].kind == "budget");
  CHECK_THAT(all, Contains("weakly_constrained: weakly constrained: gamma (3σ 1.72 deg), roll about the viewing axis"));
  CHECK(c3reg::faces_text(face.best_unit, 0.95) == "tz-");

  c3reg::UncertaintyEstimate saddle;
  saddle.positive_definite = false;
  v = c3reg::judge_registration({good}, &saddle, nullptr, 0.9, 0.5, reg, q);
  REQUIRE(v.findings.size() == 1);
  CHECK(v.findings[0].kind == "not_at_minimum");

  // Suspect frames are named with their tolerance, unless their loss's per-frame test is not one to judge by.
  c3reg::FrameScores frames;
  frames.frames = {0, 1, 2};
  frames.suspect = {false, true, false};
  frames.tolerance_deg = frames.tolerance_mm = 0.5;
  v = c3reg::judge_registration({good}, &u, &frames, 0.9, 0.5, reg, q);
  REQUIRE(v.findings.size() == 1);
  CHECK(v.findings[0].kind == "suspect_frames");
  CHECK_THAT(v.findings[0].text, Contains("1 of 3 frames") && Contains("more than 0.5 deg or 0.5 mm") &&
                                     Contains("frames 1;"));
  frames.in_verdict = false;
  CHECK(c3reg::judge_registration({good}, &u, &frames, 0.9, 0.5, reg, q).status == "converged");
}

TEST_CASE("synth: the start is perturbed about the centre of the seen region, recorded in gt.yaml", "[quality][synth]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  const YAML::Node gt = YAML::LoadFile(seq + "/gt.yaml");
  REQUIRE(gt["perturbation_pivot"].as<std::string>() == "seen_region");
  const auto pv = gt["perturbation_pivot_model_mm"].as<std::vector<double>>();
  const auto pp = gt["perturbation_params"].as<std::vector<double>>();
  REQUIRE(pv.size() == 3);
  REQUIRE(pp.size() == 6);
  const Eigen::Isometry3d T_gt = c3reg::read_transform_file(seq + "/gt.yaml", "ground_truth_transform");
  const Eigen::Isometry3d T_init = c3reg::read_transform_file(seq + "/gt.yaml", "initial_transform");
  c3reg::TransformParams p;
  for (int i = 0; i < 6; ++i) p[i] = pp[i];
  const Eigen::Vector3d pivot(pv[0], pv[1], pv[2]);
  const Eigen::Translation3d P(pivot);
  const Eigen::Isometry3d expected = T_gt * P * c3reg::transform_from_params(p) * P.inverse();
  CHECK((expected.matrix() - T_init.matrix()).cwiseAbs().maxCoeff() < 1e-9);
  // The seen region is inside the colon the camera travels through: within a lumen's width of the camera track.
  const auto poses = gt["camera_poses_T_world_camera_row_major"];
  double nearest = 1e9;
  for (const auto& row : poses) {
    const auto m = row.as<std::vector<double>>();
    const Eigen::Vector3d camera_world(m[3], m[7], m[11]);
    nearest = std::min(nearest, (T_gt.inverse() * camera_world - pivot).norm());
  }
  CHECK(nearest < 40);
  // About the seen region, the start's error in the registration's parameters is the drawn perturbation itself:
  // 2-4 deg and 2-4 mm per axis, whatever the mesh's origin.
  const c3reg::TransformParams in_pivot = c3reg::pivot_params_error(T_init, T_gt, pivot);
  for (int i = 0; i < 6; ++i) CHECK(std::abs(in_pivot[i]) == Approx(std::abs(p[i])).margin(1e-9));
}

TEST_CASE("register: result.yaml carries a verdict, an uncertainty and per-frame scores, evaluate checks them",
          "[quality][end-to-end]") {
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("quality");
  const std::string common = "register " + seq + "/config.yaml --quiet --set keyframes.K=3"
                             " --set registration.scales=[0.25]"
                             " --set 'optimizer=[{plugin: cmaes, population: 16, max_generations: 40, tol_sigma: 1e-4}]'";
  auto reg = c3reg_test::run_c3reg(common + " --out " + out / "r");
  INFO(reg.output);
  REQUIRE(reg.exit_code == 0);
  CHECK_THAT(reg.output, Contains("verdict: "));
  const YAML::Node result = YAML::LoadFile(out / "r/result.yaml");
  const std::string status = result["verdict"]["status"].as<std::string>();
  CHECK((status == "converged" || status == "check"));
  REQUIRE(result["uncertainty"]["positive_definite"].as<bool>());
  // The synthetic config registers with gradient correlation, whose calibrated edge error the uncertainty uses.
  CHECK(result["config"]["loss"]["plugin"].as<std::string>() == "depth_gc");
  CHECK(result["uncertainty"]["edge_error_px"].as<double>() == 0.1);
  CHECK(result["uncertainty"]["edge_error_from"].as<std::string>() == "loss 'depth_gc' (calibrated)");
  for (const char* key : {"alpha_deg", "beta_deg", "gamma_deg", "tx_mm", "ty_mm", "tz_mm"}) {
    const double s = result["uncertainty"]["sigma"][key].as<double>();
    CHECK(s > 0);
    CHECK(s < 10);  // one stage at 338x270 px resolves degrees and mm (the resolution term dominates), not worse
  }
  CHECK(result["frame_scores"]["frames"].as<int>() == 30);
  std::ifstream csv(out / "r/frame_scores.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  CHECK(lines == 31);
  CHECK(std::filesystem::exists(out / "r/frame_scores.png"));

  auto eval = c3reg_test::run_c3reg("evaluate " + out / "r/result.yaml --gt " + seq + "/gt.yaml --initial");
  INFO(eval.output);
  REQUIRE(eval.exit_code == 0);
  CHECK(field(eval.output, "mtre_mean_mm") > 0);
  CHECK(field(eval.output, "mtre_max_mm") >= field(eval.output, "mtre_mean_mm"));
  CHECK(field(eval.output, "initial_mtre_mean_mm") > field(eval.output, "mtre_mean_mm"));
  CHECK(field(eval.output, "sigma_gamma_deg") > 0);
  field(eval.output, "within_3_sigma");
}

TEST_CASE("register: a stage that ends at a face is recentred, and the verdict names a face it cannot leave",
          "[quality][end-to-end]") {
  // Bounds of ±1.5 mm against a start 2-4 mm off per axis: the truth lies outside the first box.
  const std::string seq = c3reg_test::small_sequence_dir();
  c3reg_test::TempDir out("faces");
  const std::string common = "register " + seq + "/config.yaml --quiet --set keyframes.K=3 --set registration.translation_bound_mm=1.5"
                             " --set registration.scales=[0.25]"
                             " --set 'optimizer=[{plugin: cmaes, population: 16, max_generations: 60, tol_sigma: 1e-4}]'"
                             " --set quality.uncertainty=false --set quality.frame_scores=false";
  auto stuck = c3reg_test::run_c3reg(common + " --set registration.face_recentres=0 --out " + out / "stuck");
  INFO(stuck.output);
  REQUIRE(stuck.exit_code == 0);
  CHECK_THAT(stuck.output, Contains("at_face: stage 1 ended at a face of its search box"));
  auto moved = c3reg_test::run_c3reg(common + " --set registration.face_recentres=6 --out " + out / "moved");
  INFO(moved.output);
  REQUIRE(moved.exit_code == 0);
  CHECK_THAT(moved.output, Contains("(recentred 1)"));
  auto error_of = [&](const std::string& dir) {
    auto e = c3reg_test::run_c3reg("evaluate " + out / dir + "/result.yaml --gt " + seq + "/gt.yaml");
    INFO(e.output);
    REQUIRE(e.exit_code == 0);
    return field(e.output, "mtre_mean_mm");
  };
  CHECK_THAT(moved.output, !Contains("at_face"));
  CHECK(error_of("moved") < error_of("stuck"));
}
