// result.yaml's quality keys (see the header).
#include "c3reg/quality/quality_yaml.h"

#include <cmath>

#include "c3reg/config.h"
#include "c3reg/error.h"

namespace c3reg {

namespace {

YAML::Node per_parameter(const TransformParams& v) {
  YAML::Node n;
  for (int i = 0; i < 6; ++i) n[transform_param_key(i)] = transform_param_display(i, v[i]);
  return n;
}

}  // namespace

YAML::Node verdict_yaml(const Verdict& verdict) {
  YAML::Node n;
  n["status"] = verdict.status;
  n["findings"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& f : verdict.findings) {
    YAML::Node item;
    item["kind"] = f.kind;
    item["text"] = f.text;
    n["findings"].push_back(item);
  }
  return n;
}

YAML::Node uncertainty_yaml(const UncertaintyEstimate& u, const Mesh& mesh) {
  YAML::Node n;
  n["method"] = "block jackknife over " + std::to_string(u.blocks) +
                " image tiles of the keyframes plus the spread of the keyframes' own minima, both linearized with "
                "the loss's curvature at the result";
  n["parametrization"] = "T = T_final * P * D(delta) * P^-1, P the translation to pivot_model_mm";
  n["pivot_model_mm"] = flow_list({u.pivot_model_mm.x(), u.pivot_model_mm.y(), u.pivot_model_mm.z()});
  n["positive_definite"] = u.positive_definite;
  n["sigma"] = per_parameter(u.sigma);
  // The two parts of the covariance, for whoever checks them apart.
  n["sigma_tiles"] = per_parameter(u.covariance_tiles.diagonal().cwiseSqrt());
  n["sigma_keyframes"] = per_parameter(u.covariance_keyframes.diagonal().cwiseSqrt());
  n["keyframe_dof"] = u.keyframe_dof;
  n["sigma_resolution"] = per_parameter(u.covariance_resolution.diagonal().cwiseSqrt());
  n["edge_error_px"] = u.edge_error.px;  // the resolution term's c (quality.edge_error_px, or the loss's own)
  n["edge_error_from"] = u.edge_error.from;
  n["roll_sigma_deg"] = u.roll_sigma_rad * 180 / M_PI;
  n["vertex_sigma_mm"] = vertex_displacement_sigma_mm(mesh, u.pivot_model_mm, u.covariance);
  n["newton_step"] = per_parameter(u.newton_step);
  std::vector<double> cov(u.covariance.data(), u.covariance.data() + 36);  // symmetric: row- = column-major
  n["covariance_rad_mm_row_major"] = flow_list(cov);
  n["loss_at_result"] = u.loss_at_result;
  n["keyframe_renders"] = u.evaluations;
  return n;
}

YAML::Node frame_scores_yaml(const FrameScores& s) {
  YAML::Node n;
  n["file"] = "frame_scores.csv";
  n["frames"] = static_cast<long>(s.frames.size());
  n["scale"] = s.scale;
  n["loss"] = s.loss_name;
  n["median_loss"] = s.median;
  n["mad_loss"] = s.mad;
  n["keyframe_max_loss"] = s.keyframe_max;
  n["tolerance_deg"] = s.tolerance_deg;
  n["tolerance_mm"] = s.tolerance_mm;
  n["suspect_frames"] = s.suspect_count();
  if (!s.in_verdict)
    n["in_verdict"] = "no: scored with the registration's loss '" + s.loss_name +
                      "', whose per-frame test is unmeasured (the edge product's flagged 16-60 % of exact frames; "
                      "docs/results.md); set quality.frame_loss to judge them";
  return n;
}

bool read_reported_uncertainty(const YAML::Node& result, const std::string& path, ReportedUncertainty* out) {
  const YAML::Node u = result["uncertainty"];
  if (!u) return false;
  try {
    const auto pivot = u["pivot_model_mm"].as<std::vector<double>>();
    if (pivot.size() != 3) fail(path + ": uncertainty.pivot_model_mm must hold 3 numbers");
    out->pivot_model_mm = Eigen::Vector3d(pivot[0], pivot[1], pivot[2]);
    for (int i = 0; i < 6; ++i) {
      const std::string key = transform_param_key(i);
      const double v = u["sigma"][key].as<double>();
      out->sigma[i] = i < 3 ? v * M_PI / 180 : v;
    }
    out->vertex_sigma_mm = u["vertex_sigma_mm"].as<double>();
  } catch (const YAML::Exception& e) {
    fail(path + ": uncertainty: " + e.what());
  }
  return true;
}

}  // namespace c3reg
