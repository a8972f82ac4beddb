// The report's sections about a registration result folder: verdict, transform and how far it moved, stages and
// their convergence, uncertainty, keyframe overlays and per-frame scores (see report.h).
#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/image_io.h"
#include "c3reg/quality/registration_error.h"
#include "c3reg/quality/uncertainty.h"
#include "c3reg/report/result_csv.h"
#include "c3reg/transform.h"
#include "c3reg/transform_file.h"
#include "report_sections.h"

namespace c3reg::report {

namespace fs = std::filesystem;

namespace {

constexpr int kOverlayDisplayScale = 4;  // the last stage's overlays are small (85x68 px at scale 0.25)

void verdict_section(HtmlWriter* page, const YAML::Node& result, const std::string& file) {
  page->element("h2", "Verdict");
  const YAML::Node verdict = result["verdict"];
  if (!verdict) {
    page->note("result.yaml has no verdict (written by an older c3reg).");
    return;
  }
  const std::string status = scalar_text(verdict["status"]);
  page->open("p");
  page->text("Status: ");
  page->element("span", status.empty() ? "(none)" : status, {{"class", "status-" + status}});
  page->close("p");
  const YAML::Node findings = verdict["findings"];
  if (!findings || findings.size() == 0) {
    page->element("p", "No findings.");
    return;
  }
  if (!findings.IsSequence()) throw Error(file + ": 'verdict.findings' is not a list");
  page->open("ul");
  for (const auto& f : findings) {
    page->open("li");
    page->element("b", scalar_text(f["kind"]));
    page->text(": " + scalar_text(f["text"]));
    page->close("li");
  }
  page->close("ul");
}

// The pivot the registration turned the model about: the uncertainty's, else the last stage's.
bool result_pivot(const YAML::Node& result, Eigen::Vector3d* pivot) {
  YAML::Node p = child(result, {"uncertainty", "pivot_model_mm"});
  if (!p && result["stages"] && result["stages"].size() > 0)
    p = result["stages"][result["stages"].size() - 1]["pivot_model_mm"];
  if (!p || !p.IsSequence() || p.size() != 3) return false;
  for (int i = 0; i < 3; ++i) (*pivot)[i] = p[i].as<double>();
  return true;
}

void matrix_table(HtmlWriter* page, const YAML::Node& matrix, const std::string& file, const std::string& key) {
  if (!matrix || !matrix.IsSequence() || matrix.size() != 16)
    throw Error(file + ": '" + key + ".matrix_row_major' is not a list of 16 numbers");
  page->open("table", {{"class", "matrix"}});
  for (int r = 0; r < 4; ++r) {
    page->open("tr");
    for (int c = 0; c < 4; ++c) page->element("td", scalar_text(matrix[4 * r + c]), {{"class", "num"}});
    page->close("tr");
  }
  page->close("table");
}

void transform_section(HtmlWriter* page, const YAML::Node& result, const std::string& file) {
  page->element("h2", "Transform");
  page->element("p", "final_transform: T_world_model (the mesh's frame into the world), mm; rotation part "
                     "dimensionless. Values as written in result.yaml.");
  matrix_table(page, child(result, {"final_transform", "matrix_row_major"}), file, "final_transform");
  const Eigen::Isometry3d T_final = transform_in_yaml(result, file, "final_transform");
  if (!result["initial_transform"]) {
    page->note("result.yaml has no initial_transform: how far the registration moved is not known.");
    return;
  }
  const Eigen::Isometry3d T_initial = transform_in_yaml(result, file, "initial_transform");
  if (result["refinement"])
    page->note("This registration refined the hand-eye X: final_transform holds with the refined X, initial_transform "
               "with the config's, so part of the difference below is the change of calibration (G = B_cal E^-1 "
               "B_cal^-1), not a misalignment the search corrected.");
  auto params_row = [&](const char* name, const Eigen::Isometry3d& T) {
    const TransformParams p = params_from_transform(T);
    std::vector<std::string> row = {name};
    for (int i = 0; i < 6; ++i) row.push_back(number_text(transform_param_display(i, p[i]), 6));
    return row;
  };
  page->element("p", "Parameters in C3VD's modelTransform convention (X-Y-Z Euler angles, translation):");
  page->table({"transform", "alpha (deg)", "beta (deg)", "gamma (deg)", "tx (mm)", "ty (mm)", "tz (mm)"},
              {params_row("initial", T_initial), params_row("final", T_final)});
  const TransformError moved = transform_error(T_initial, T_final);
  std::vector<std::vector<std::string>> rows = {
      {"rotation of T_initial^-1 T_final (norm of its Euler angles)", number_text(moved.rotation_deg, 4), "deg"},
      {"translation of T_initial^-1 T_final (depends on the mesh's origin)", number_text(moved.translation_mm, 4),
       "mm"}};
  Eigen::Vector3d pivot;
  if (result_pivot(result, &pivot)) {
    // In the search's own parameters about the pivot, as the stages and the uncertainty use them.
    const TransformParams d = pivot_params_error(T_final, T_initial, pivot);
    for (int i = 0; i < 6; ++i)
      rows.push_back({std::string(transform_param_name(i)) + " about the pivot",
                      number_text(transform_param_display(i, d[i]), 4), transform_param_unit(i)});
    rows.push_back({"displacement of the pivot point", number_text((T_final * pivot - T_initial * pivot).norm(), 4),
                    "mm"});
  }
  page->element("h3", "How far it moved from the initial transform");
  page->table({"measure", "value", "unit"}, rows);
}

void stages_section(HtmlWriter* page, const YAML::Node& result, const std::string& file, const std::string& dir,
                    const std::string& loss_name) {
  page->element("h2", "Stages");
  const YAML::Node stages = result["stages"];
  if (!stages || !stages.IsSequence() || stages.size() == 0) {
    page->note("result.yaml lists no stages.");
  } else {
    std::vector<std::vector<std::string>> rows;
    for (std::size_t s = 0; s < stages.size(); ++s) {
      const YAML::Node st = stages[s];
      const std::string key = "stages." + std::to_string(s + 1);
      const YAML::Node px = st["image_px"];
      const std::string size = px && px.IsSequence() && px.size() == 2 ? px[0].Scalar() + " x " + px[1].Scalar() : "-";
      std::string stop = scalar_text(st["stop_reason"]);
      if (!scalar_text(st["message"]).empty()) stop += " (" + scalar_text(st["message"]) + ")";
      rows.push_back({std::to_string(s + 1), number_cell(st["scale"], file, key + ".scale"), size,
                      scalar_text(st["optimizer"]), scalar_text(st["evaluations"]), scalar_text(st["generations"]),
                      stop, number_cell(st["best_loss"], file, key + ".best_loss", 8),
                      number_cell(st["wall_time_s"], file, key + ".wall_time_s", 3),
                      scalar_text(st["recentres"])});
    }
    page->table({"stage", "scale", "image (px)", "optimizer", "evaluations", "generations", "stop reason",
                 "best loss", "wall time (s)", "recentres"},
                rows);
    const std::string initial = number_cell(result["loss_initial"], file, "loss_initial", 8);
    const std::string final_loss = number_cell(result["loss_final"], file, "loss_final", 8);
    page->element("p", "Loss " + loss_name + ": initial " + initial + ", final " + final_loss +
                           " (over the keyframes at scale " + number_cell(result["loss_scale"], file, "loss_scale") +
                           "); whole run " + number_cell(result["wall_time_s"], file, "wall_time_s", 3) + " s.");
  }
  page->element("h3", "Convergence");
  const std::string csv = join_path(dir, "generations.csv");
  if (!path_exists(csv)) {
    page->note("No generations.csv in the folder: no convergence plot.");
    return;
  }
  const std::vector<GenerationRow> rows = read_generations_csv(csv);
  if (rows.empty()) {
    page->note("generations.csv has no rows: no convergence plot.");
    return;
  }
  page->image(convergence_chart(rows, loss_name), "convergence");
}

void uncertainty_section(HtmlWriter* page, const YAML::Node& result, const std::string& file) {
  page->element("h2", "Uncertainty (1 sigma)");
  const YAML::Node u = result["uncertainty"];
  if (!u || !u["sigma"]) {
    page->note("result.yaml has no uncertainty (quality.uncertainty was off, or an older c3reg wrote it).");
    return;
  }
  if (scalar_text(u["positive_definite"]) == "false")
    page->note("The loss's curvature at the result is not positive definite: these sigmas do not describe a minimum.");
  std::vector<std::string> header = {"parameter", "unit", "sigma"};
  const char* parts[3] = {"sigma_tiles", "sigma_keyframes", "sigma_resolution"};
  for (const char* part : parts)
    if (u[part]) header.push_back(part);
  std::vector<std::vector<std::string>> rows;
  for (int i = 0; i < 6; ++i) {
    const std::string key = transform_param_key(i);
    std::vector<std::string> row = {transform_param_name(i), transform_param_unit(i),
                                    number_cell(u["sigma"][key], file, "uncertainty.sigma." + key)};
    for (const char* part : parts)
      if (u[part]) row.push_back(number_cell(u[part][key], file, std::string("uncertainty.") + part + "." + key));
    rows.push_back(row);
  }
  page->table(header, rows);
  const std::string roll = number_cell(u["roll_sigma_deg"], file, "uncertainty.roll_sigma_deg");
  const std::string vertex = number_cell(u["vertex_sigma_mm"], file, "uncertainty.vertex_sigma_mm");
  page->table({"measure", "value", "unit"}, {{"roll about the mean viewing axis", roll, "deg"},
                                             {"RMS displacement of the mesh's vertices", vertex, "mm"}});
  page->element("p", "Method: " + scalar_text(u["method"]) + ". Parametrization: " + scalar_text(u["parametrization"]) +
                         ".");
}

// A list's scalars, comma-separated ("" for a node that is none).
std::string list_text(const YAML::Node& node) {
  std::string out;
  if (node && node.IsSequence())
    for (const auto& item : node) out += (out.empty() ? "" : ", ") + scalar_text(item);
  return out;
}

// Only for a registration that refined the hand-eye X or the time offset (registration.refine).
void refinement_section(HtmlWriter* page, const YAML::Node& result, const std::string& file) {
  const YAML::Node r = result["refinement"];
  if (!r || !r["parameters"]) return;
  page->element("h2", "Hand-eye and time-offset refinement");
  page->element("p", "Refined: " + list_text(r["refined"]) + " over keyframes " + list_text(r["keyframes"]) +
                         " at scale " + number_cell(r["scale"], file, "refinement.scale") + "; loss " +
                         number_cell(r["loss_before"], file, "refinement.loss_before", 8) + " before, " +
                         number_cell(r["loss_after"], file, "refinement.loss_after", 8) + " after; " +
                         number_cell(r["wall_time_s"], file, "refinement.wall_time_s", 3) + " s.");
  if (r["not_observable"] && r["not_observable"].size() > 0)
    page->note("Not observable from this trajectory, kept at the config's value: " + list_text(r["not_observable"]) +
               ". The model transform takes up what they would change.");
  std::vector<std::vector<std::string>> rows;
  for (const auto& kv : r["parameters"]) {
    const std::string name = kv.first.as<std::string>();
    if (name.rfind("model_", 0) == 0) continue;  // the model's change is the transform section's
    const YAML::Node p = kv.second;
    const bool searched = scalar_text(p["searched"]) == "true";
    const std::string at = "refinement.parameters." + name;
    rows.push_back({name, scalar_text(p["unit"]), number_cell(p["change"], file, at + ".change", 4),
                    searched ? number_cell(p["sigma"], file, at + ".sigma", 3) : "not searched",
                    number_cell(p["observable_fraction"], file, at + ".observable_fraction", 3)});
  }
  page->table({"parameter", "unit", "change", "sigma", "observable fraction"}, rows);
  page->element("p", "Refined pose_start_time_s: " + number_cell(r["pose_start_time_s"], file, "refinement.pose_start_time_s", 10) +
                         " s. rendergt --transform result.yaml renders with the refined X and offset.");
}

void legend(HtmlWriter* page) {
  page->open("p");
  page->text("Legend:");
  const std::pair<const char*, const char*> entries[3] = {
      {"#00ff00", "target edges (from the frame's target)"},
      {"#ff00ff", "rendered edges (the mesh at the transform)"},
      {"#ffffff", "both"}};
  for (const auto& [colour, text] : entries) {
    page->element("span", "", {{"class", "swatch"}, {"style", std::string("background:") + colour}});
    page->text(text);
  }
  page->text(". Grey: the video frame, darkened.");
  page->close("p");
}

void overlays_section(HtmlWriter* page, const YAML::Node& result, const std::string& dir, const FrameScores* scores) {
  page->element("h2", "Keyframe overlays");
  const YAML::Node keyframes = result["keyframes"];
  if (!keyframes || !keyframes.IsSequence() || keyframes.size() == 0 || !path_exists(join_path(dir, "overlays"))) {
    page->note("No overlays in the folder (registration.write_overlays was off).");
    return;
  }
  legend(page);
  for (const auto& k : keyframes) {
    const int frame = k.as<int>();
    std::string frame_loss;
    if (scores)
      for (std::size_t i = 0; i < scores->frames.size(); ++i)
        if (scores->frames[i] == frame) frame_loss = number_text(scores->loss[i], 5);
    page->open("div");
    for (const char* which : {"initial", "final"}) {
      char name[64];
      std::snprintf(name, sizeof name, "keyframe_%04d_%s.png", frame, which);
      const std::string path = join_path(join_path(dir, "overlays"), name);
      page->open("figure");
      if (path_exists(path)) {
        cv::Mat image = read_image(path);
        page->image(image, std::string("overlay ") + name, kOverlayDisplayScale);
      } else {
        page->note(std::string("missing: overlays/") + name);
      }
      std::string caption = "frame " + std::to_string(frame) + ", " + which + " transform";
      if (std::string(which) == "final" && !frame_loss.empty()) caption += ", frame loss " + frame_loss;
      page->element("figcaption", caption);
      page->close("figure");
    }
    page->close("div");
  }
  page->element("p", "Stage loss over all keyframes: initial " + scalar_text(result["loss_initial"]) + ", final " +
                         scalar_text(result["loss_final"]) + ". A frame's loss is from frame_scores.csv (scale " +
                         scalar_text(child(result, {"frame_scores", "scale"})) + ").");
}

void frame_scores_section(HtmlWriter* page, const YAML::Node& result, const std::string& file, const std::string& dir,
                          const FrameScores* scores, const std::string& loss_name) {
  page->element("h2", "Per-frame scores");
  const YAML::Node fs_node = result["frame_scores"];
  if (!scores) {
    page->note("No frame_scores.csv in the folder (quality.frame_scores was off).");
    return;
  }
  // Results written before the scores had their own loss and tolerances show the registration's loss, and "-".
  const std::string scored_with = fs_node && fs_node["loss"] ? scalar_text(fs_node["loss"]) : loss_name;
  if (fs_node) {
    auto tolerance = [&](const char* key, const char* unit) {
      return fs_node[key] ? number_cell(fs_node[key], file, std::string("frame_scores.") + key) + " " + unit
                          : std::string("-");
    };
    page->table({"frames", "scale", "scored with", "median loss", "MAD", "worst keyframe loss", "tolerance",
                 "suspect frames"},
                {{scalar_text(fs_node["frames"]), number_cell(fs_node["scale"], file, "frame_scores.scale"), scored_with,
                  number_cell(fs_node["median_loss"], file, "frame_scores.median_loss", 5),
                  number_cell(fs_node["mad_loss"], file, "frame_scores.mad_loss", 5),
                  number_cell(fs_node["keyframe_max_loss"], file, "frame_scores.keyframe_max_loss", 5),
                  tolerance("tolerance_deg", "deg") + ", " + tolerance("tolerance_mm", "mm"),
                  scalar_text(fs_node["suspect_frames"])}});
    page->note("A frame is suspect when its own loss, with its camera turned or shifted by twice the tolerance "
               "along any of its six axes, falls below its loss at the registered pose by more than a tenth of "
               "its steepest rise: its own minimum lies beyond the tolerance. frame_scores.csv has each frame's "
               "shifts (in tolerances) and that drop.");
  }
  // The registration drew this plot; a folder without it gets it drawn from the CSV.
  const std::string png = join_path(dir, "frame_scores.png");
  page->image(path_exists(png) ? read_image(png) : frame_scores_chart(*scores, scored_with), "frame scores");
}

}  // namespace

void registration_sections(HtmlWriter* page, const std::string& dir) {
  const std::string file = join_path(dir, "result.yaml");
  const YAML::Node result = load_yaml_file(file, "registration result");
  try {
    const std::string plugin = scalar_text(child(result, {"config", "loss", "plugin"}));
    const std::string loss_name = plugin.empty() ? "the" : plugin;
    page->open("p");
    page->text("Registration by c3reg " + scalar_text(result["c3reg_version"]) + " (commit " +
               scalar_text(result["git_commit"]) + ") on " + scalar_text(result["date_utc"]) + ", " +
               scalar_text(result["machine"]) + "; config " + scalar_text(result["config_file"]) + ", loss " +
               loss_name + ", domain " + scalar_text(result["domain"]) + ".");
    page->close("p");
    std::unique_ptr<FrameScores> scores;
    if (path_exists(join_path(dir, "frame_scores.csv")))
      scores = std::make_unique<FrameScores>(read_frame_scores_csv(join_path(dir, "frame_scores.csv")));
    verdict_section(page, result, file);
    transform_section(page, result, file);
    stages_section(page, result, file, dir, loss_name);
    uncertainty_section(page, result, file);
    refinement_section(page, result, file);
    overlays_section(page, result, dir, scores.get());
    frame_scores_section(page, result, file, dir, scores.get(), loss_name);
  } catch (const YAML::Exception& e) {
    throw Error(file + ": " + e.what());
  }
}

}  // namespace c3reg::report
