// The landscape job: load the registration's inputs once, then per chosen stage build that stage's objective
// about the given transform, slice it, and write stage<N>_slices.{csv,png} (and stage<N>_pair.{csv,png}) and
// landscape.yaml into a staged folder.
#include "c3reg/analysis/landscape_job.h"

#include <yaml-cpp/yaml.h>

#include <chrono>

#include "c3reg/analysis/landscape.h"
#include "c3reg/analysis/landscape_plot.h"
#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/image_io.h"
#include "c3reg/refinement_stage.h"
#include "c3reg/registration_inputs.h"
#include "c3reg/transform_file.h"

namespace c3reg::analysis {

namespace {

std::vector<double> vector_of(const Eigen::Matrix<double, 6, 1>& v) { return {v.data(), v.data() + 6}; }

// 0-based stage indices the options choose.
std::vector<int> chosen_stages(const RunConfig& run, const LandscapeOptions& options) {
  std::vector<int> stages;
  if (options.stages.empty())
    for (std::size_t s = 0; s < run.registration.scales.size(); ++s) stages.push_back(static_cast<int>(s));
  for (int s : options.stages) stages.push_back(s - 1);
  return stages;
}

YAML::Node mark_yaml(const MarkedPoint& m) {
  YAML::Node n;
  n["unit"] = flow_list(vector_of(m.unit));
  n["inside_box"] = m.inside_box();
  n["loss"] = m.loss;
  return n;
}

YAML::Node stage_yaml(const StageLandscape& L, const EdgeSettings& edges, int points, const std::string& prefix) {
  YAML::Node n;
  n["stage"] = L.stage + 1;
  n["scale"] = L.scale;
  n["sigma_px"] = edges.sigma_px;
  n["rotation_bound_rad"] = L.half_range[0];
  n["translation_bound_mm"] = L.half_range[3];
  n["points"] = points;
  n["loss_at_center"] = L.loss_at_center;
  for (const auto& m : L.marks) n["marks"][m.name] = mark_yaml(m);
  for (const auto& s : L.slices) {
    YAML::Node p;
    const int i = s.argmin();
    p["min_unit"] = i >= 0 ? s.unit[i] : NAN;
    p["min_physical"] = i >= 0 ? s.physical[i] : NAN;
    p["unit_of_physical"] = parameter_unit(s.parameter);
    p["min_loss"] = i >= 0 ? s.loss[i] : NAN;
    p["min_at_face"] = s.min_at_face();
    for (const auto& m : L.marks) {
      p[m.name + "_unit"] = m.unit[s.parameter];
      p["loss_at_" + m.name] = m.slice_loss[s.parameter];
    }
    n["parameters"][parameter_names()[s.parameter]] = p;
  }
  if (L.pair) {
    const Slice2D& s = *L.pair;
    YAML::Node p;
    p["parameters"].push_back(parameter_names()[s.parameter_a]);
    p["parameters"].push_back(parameter_names()[s.parameter_b]);
    p["parameters"].SetStyle(YAML::EmitterStyle::Flow);
    p["points"] = static_cast<int>(s.unit_a.size());
    const auto [ia, ib] = s.argmin();
    if (ia >= 0) {
      p["min_unit"] = flow_list({s.unit_a[ia], s.unit_b[ib]});
      p["min_loss"] = s.loss[ib * s.unit_a.size() + ia];
      const int last = static_cast<int>(s.unit_a.size()) - 1;
      p["min_at_face"] = ia == 0 || ib == 0 || ia == last || ib == last;
    }
    p["csv"] = prefix + "_pair.csv";
    p["plot"] = prefix + "_pair.png";
    n["pair"] = p;
  }
  n["csv"] = prefix + "_slices.csv";
  n["plot"] = prefix + "_slices.png";
  n["evaluations"] = L.evaluations;
  n["renders"] = L.renders;
  n["wall_time_s"] = L.wall_time_s;
  return n;
}

}  // namespace

void check_landscape_options(const RunConfig& run, const LandscapeOptions& options) {
  const int n = static_cast<int>(run.registration.scales.size());
  for (int s : options.stages)
    if (s < 1 || s > n)
      fail("--stages " + std::to_string(s) + ": expected a stage number from 1 to " + std::to_string(n) +
           " (the config's registration.scales has " + std::to_string(n) + ")");
  const std::size_t chosen = options.stages.empty() ? n : options.stages.size();
  if (options.points.size() != 1 && options.points.size() != chosen)
    fail("--points: expected one count for every stage or one per chosen stage (" + std::to_string(chosen) +
         "), got " + std::to_string(options.points.size()));
  for (int p : options.points)
    if (p < 3) fail("--points " + std::to_string(p) + ": expected at least 3 points per slice");
  if (options.pair) {
    if (options.pair->first == options.pair->second) fail("--pair: expected two different parameters");
    if (options.pair_points < 3) fail("--pair-points " + std::to_string(options.pair_points) + ": expected at least 3");
  }
  if (options.transform_path.empty()) fail("--transform: expected a result.yaml, gt.yaml or transform file");
  if (options.out_dir.empty()) fail("--out: expected an output folder");
}

void run_landscape(const RunConfig& run_config, const Registry& registry, const LandscapeOptions& options,
                   std::ostream& log) {
  // A refined result's transform holds with its refined hand-eye X and offset: the landscape is of those cameras.
  RunConfig run = run_config;
  if (!options.transform_path.empty() && path_exists(options.transform_path))
    read_refined_sequence(load_yaml_file(options.transform_path, "file"), options.transform_path,
                          &run.sequence.hand_eye, &run.sequence.pose_start_time_s);
  const auto t_start = std::chrono::steady_clock::now();
  check_landscape_options(run, options);
  // Every file is read, and the output folder refused if it exists, before the first render.
  std::string transform_key;
  const Eigen::Isometry3d T_center =
      read_transform_file(options.transform_path, {"final_transform", "ground_truth_transform"}, &transform_key);
  std::optional<Eigen::Isometry3d> T_truth;
  if (!options.gt_path.empty()) T_truth = read_transform_file(options.gt_path, "ground_truth_transform");
  const Eigen::Isometry3d T_start = transform_from_params(run.sequence.initial_transform);
  StagedDir staged(options.out_dir, options.overwrite);
  RegistrationInputs inputs = load_registration_inputs(run, registry);
  std::vector<std::pair<std::string, Eigen::Isometry3d>> marks;
  long first_box_evaluations = 0;
  if (T_truth) marks.emplace_back("truth", *T_truth);
  marks.emplace_back("start", T_start);

  YAML::Node out = run_provenance_yaml(run);
  out["transform_file"] = options.transform_path;
  out["transform_key"] = transform_key;
  out["center_transform"] = transform_yaml(T_center);
  out["start_transform"] = transform_yaml(T_start);
  if (T_truth) {
    out["gt_file"] = options.gt_path;
    out["truth_transform"] = transform_yaml(*T_truth);
    // Where the truth lies in the box the registration's first stage searched (about the start, with the pivot
    // at the keyframe cameras): outside it, no search of that stage can reach it.
    auto first = make_stage_objective(run, inputs, 0, T_start, stage_half_range(run.registration, 0));
    const MarkedPoint truth = mark_point(*first, "truth", *T_truth);
    YAML::Node n = mark_yaml(truth);
    n["loss_at_start"] = first->evaluate({Eigen::VectorXd::Zero(6)})[0];
    out["truth_in_first_stage_box_about_start"] = n;
    first_box_evaluations = 8;  // mark_point's 7 and the start
    log << "c3reg landscape: the truth lies at unit " << number_list_text(vector_of(truth.unit))
        << " of the first stage's box about the start (" << (truth.inside_box() ? "inside" : "OUTSIDE") << ")\n";
  }

  long evaluations = first_box_evaluations,
       renders = first_box_evaluations * static_cast<long>(inputs.keyframes.size());
  const std::vector<int> stages = chosen_stages(run, options);
  for (std::size_t c = 0; c < stages.size(); ++c) {
    const int stage = stages[c];
    StageLandscapeOptions so;
    so.points = options.points.size() == 1 ? options.points[0] : options.points[c];
    so.pair = options.pair;
    so.pair_points = options.pair_points;
    const TransformParams half_range = stage_half_range(run.registration, stage);
    auto objective = make_stage_objective(run, inputs, stage, T_center, half_range);
    const double scale = run.registration.scales[stage];
    const StageLandscape L = stage_landscape(*objective, stage, scale, so, marks);
    const std::string prefix = "stage" + std::to_string(stage + 1);
    write_file_atomically(join_path(staged.path(), prefix + "_slices.csv"), slices_csv(L));
    write_image(join_path(staged.path(), prefix + "_slices.png"), draw_stage_slices(L));
    if (L.pair) {
      write_file_atomically(join_path(staged.path(), prefix + "_pair.csv"), pair_csv(*L.pair));
      write_image(join_path(staged.path(), prefix + "_pair.png"), draw_stage_pair(L));
    }
    out["stages"].push_back(stage_yaml(L, run.edges, so.points, prefix));
    evaluations += L.evaluations;
    renders += L.renders;
    log << "stage " << stage + 1 << " (scale " << scale << "): " << L.evaluations << " evaluations, " << L.renders
        << " renders, " << number_text(L.wall_time_s, 3) << " s; loss at the centre " << number_text(L.loss_at_center, 6);
    for (const auto& m : L.marks) log << ", at the " << m.name << " " << number_text(m.loss, 6);
    log << "\n";
  }
  out["evaluations"] = evaluations;
  out["renders"] = renders;
  out["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out["config"] = resolved_config_yaml(run);
  write_file_atomically(join_path(staged.path(), "landscape.yaml"),
             std::string("# c3reg landscape: the registration loss through a transform, per stage (unit-box "
                         "coordinates; physical values in rad and mm).\n") +
                 yaml_text(out));
  staged.commit();
  log << "wrote " << staged.final_path() << "/landscape.yaml (" << evaluations << " evaluations, " << renders
      << " renders)\n";
}

}  // namespace c3reg::analysis
