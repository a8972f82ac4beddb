// The registration job: load and check every input, build the coarse-to-fine objectives, run the optimizer per
// stage, and write the result folder (result.yaml, generations.csv, overlays/).
#include "c3reg/registration.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <list>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/edge_objective.h"
#include "c3reg/error.h"
#include "c3reg/image_io.h"
#include "c3reg/mesh_simplify.h"
#include "c3reg/optimizer.h"
#include "c3reg/output_folder.h"
#include "c3reg/pose_log.h"
#include "c3reg/progress.h"
#include "c3reg/quality/quality_yaml.h"
#include "c3reg/refinement_stage.h"
#include "c3reg/registration_inputs.h"
#include "c3reg/sequence_inputs.h"
#include "c3reg/stage_candidates.h"
#include "c3reg/transform_file.h"

namespace c3reg {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct StageRecord {
  double scale = 1;
  std::string optimizer;
  OptimizerResult result;  // evaluations and generations summed over the recentred re-runs
  double wall_time_s = 0;
  double stage_loss = 0;
  TransformParams half_range;
  TransformParams best_unit = TransformParams::Zero();  // where the last run ended in its own box
  Eigen::Vector3d pivot_model_mm = Eigen::Vector3d::Zero();  // what the stage's rotations turned about
  int recentres = 0;
  std::vector<double> start_losses;  // the stage loss each start reached (one start unless registration.candidates > 1)
  int width_px = 0, height_px = 0;
};

struct GenerationRow {
  int stage;
  GenerationReport report;
  TransformParams delta_params;  // best-so-far relative to the stage centre
};

cv::Mat overlay_image(const cv::Mat& rgb, const KeyframeFeatures& target, const KeyframeFeatures& rendered) {
  cv::Mat gray, base;
  cv::cvtColor(rgb, gray, cv::COLOR_BGR2GRAY);
  cv::resize(gray, gray, target.edges.size(), 0, 0, cv::INTER_AREA);
  cv::cvtColor(gray * 0.5, base, cv::COLOR_GRAY2BGR);
  for (int v = 0; v < base.rows; ++v)
    for (int u = 0; u < base.cols; ++u) {
      bool t = target.edges.at<uint8_t>(v, u) != 0, r = rendered.edges.at<uint8_t>(v, u) != 0;
      if (t && r) base.at<cv::Vec3b>(v, u) = cv::Vec3b(255, 255, 255);
      else if (t) base.at<cv::Vec3b>(v, u) = cv::Vec3b(0, 255, 0);    // target edges: green
      else if (r) base.at<cv::Vec3b>(v, u) = cv::Vec3b(255, 0, 255);  // rendered edges: magenta
    }
  return base;
}

// The dry run's report: the resolved config and the stages that would run into `out_dir`.
void describe_registration(const RunConfig& run, const std::string& out_dir, std::ostream& log) {
  log << resolved_config_text(run, resolved_config_yaml(run));
  log << "dry run: would register " << run.config.path() << " into " << out_dir
      << (path_exists(out_dir) ? " (replacing the result there)" : "") << ": loss '" << run.loss.name
      << "', camera '" << run.camera.name << "', renderer '" << run.renderer.name << "', "
      << run.registration.scales.size() << " stages\n";
  for (std::size_t stage = 0; stage < run.registration.scales.size(); ++stage) {
    const TransformParams half = stage_half_range(run.registration, stage);
    log << "  stage " << stage + 1 << ": scale " << run.registration.scales[stage] << ", optimizer '"
        << run.optimizer_stages[stage].name << "', box +-" << number_text(half[0], 4) << " rad, +-"
        << number_text(half[3], 4) << " mm" << (stage > 0 ? " about the previous stage's result" : "") << "\n";
  }
  if (run.registration.refine != "model")
    log << "  then refinement: " << run.registration.refine << " over " << run.registration.refine_keyframes
        << " keyframes from the first to the last frame, optimizer '" << run.optimizer_stages.back().name << "'\n";
  log << "nothing was run or written\n";
}

}  // namespace

Eigen::Isometry3d run_registration(const RunConfig& run, const Registry& registry, const RegisterOptions& options,
                                   std::ostream& log) {
  const auto t_start = Clock::now();
  // `threads: N` caps the run's parallel regions: the objective's and the quality report's take it as an argument,
  // the renderer's own over one image as its `threads` parameter (resolve_run_config passes it on), so that a sweep
  // can run several registrations side by side, one or two threads each, without a process-wide setting.
  const SequenceSettings& seq = run.sequence;
  std::string out_dir = options.out_dir.empty() ? join_path(seq.dir, "registration") : options.out_dir;
  // Refuse an existing result, or one over the run's inputs, before any work, so a long run never ends in "cannot
  // write" and never replaces what it read.
  const std::vector<std::string> inputs = sequence_input_paths(run);
  refuse_output_over_inputs(out_dir, inputs);
  if (options.dry_run) {
    // The files are checked for existence only: reading them (the mesh, every frame) is the run's own first step.
    for (const std::string& input : inputs)
      if (!input.empty() && !path_exists(input)) fail(input + ": not found (an input " + run.config.path() + " names)");
    check_output_folder_replaceable(out_dir, options.overwrite);
    describe_registration(run, out_dir, log);
    return transform_from_params(seq.initial_transform);
  }
  StagedDir staged(out_dir, options.overwrite);

  RegistrationInputs in = load_registration_inputs(run, registry);
  const std::vector<int>& keyframes = in.keyframes;
  const std::vector<cv::Mat>& rgb = in.rgb;
  log << "c3reg register: " << keyframes.size() << " keyframes of " << in.num_frames << " frames, mesh "
      << in.mesh->triangle_count() << " triangles (loaded and BVH built in " << number_text(in.mesh_load_s, 3) << " s), "
      << in.camera->width_px() << "x" << in.camera->height_px() << " camera '" << run.camera.name << "', loss '"
      << run.loss.name << "', optimizer '" << run.optimizer_stages.front().name
      << (run.optimizer_is_list ? "' (first stage)" : "'") << ", " << feature_domain_name(in.domain) << " domain\n";

  const Eigen::Isometry3d T_initial = transform_from_params(seq.initial_transform);
  Eigen::Isometry3d T_current = T_initial;
  std::vector<StageRecord> stages;
  std::vector<GenerationRow> rows;
  std::unique_ptr<EdgeObjective> last_objective;
  std::shared_ptr<const CameraModel> last_camera;
  double loss_initial = 0, loss_final = 0;
  const std::size_t n_stages = run.registration.scales.size();
  // Meshes simplified for their stage; the renderer shares a mesh's faces, so each outlives the stages that use it.
  std::list<SimplifiedMesh> stage_meshes;
  const double nearest_mm = in.domain == FeatureDomain::Depth ? nearest_depth_mm(in.target_images) : 0.0;
  std::vector<Eigen::Isometry3d> starts{T_initial};  // each stage's starts (registration.candidates of them)
  for (std::size_t stage = 0; stage < n_stages; ++stage) {
    const double scale = run.registration.scales[stage];
    const TransformParams half_range = stage_half_range(run.registration, stage);
    const std::shared_ptr<const CameraModel> camera_s = stage_camera(run, in, stage);
    if (run.registration.simplify_px > 0 && nearest_mm > 0) {
      const auto t_simplify = Clock::now();
      const double bound_mm = simplification_error_mm(*camera_s, nearest_mm, run.registration.simplify_px);
      stage_meshes.push_back(simplify_mesh(*in.mesh, bound_mm));
      in.renderer->set_mesh(stage_meshes.back().mesh);
      log << "stage " << stage + 1 << ": mesh simplified to " << stage_meshes.back().mesh.triangle_count()
          << " triangles (bound " << number_text(bound_mm, 3) << " mm, " << run.registration.simplify_px
          << " px at the nearest target depth " << number_text(nearest_mm, 3) << " mm; "
          << number_text(seconds_since(t_simplify), 3) << " s with the BVH)\n";
    }
    const ComponentChoice& stage_optimizer = run.optimizer_stages[stage];
    // One run of the stage from a start: the optimizer in a box about it, run again about its result while that
    // lies at a face (the minimum may lie beyond: a start outside the box, as a careless manual alignment gives).
    struct StageRun {
      StageRecord record;
      Eigen::Isometry3d T_result;
      std::unique_ptr<EdgeObjective> objective;
      std::vector<EvaluatedPoint> evaluated;  // every candidate it scored, for the next stage's starts
    };
    auto run_stage_from = [&](const Eigen::Isometry3d& T_start, std::size_t start_index, std::size_t n_starts) {
      StageRun out;
      out.T_result = T_start;
      StageRecord& record = out.record;
      record.scale = scale;
      record.optimizer = stage_optimizer.name;
      record.half_range = half_range;
      record.width_px = camera_s->width_px();
      record.height_px = camera_s->height_px();
      const std::string of_starts =
          n_starts > 1 ? " start " + std::to_string(start_index + 1) + "/" + std::to_string(n_starts) : "";
      const std::string label = "stage " + std::to_string(stage + 1) + of_starts;
      for (int attempt = 0;; ++attempt) {
        out.objective = make_stage_objective(run, in, stage, out.T_result, half_range);
        auto optimizer = registry.create<Optimizer>(stage_optimizer.name, stage_optimizer.params);
        const auto t_stage = Clock::now();
        const EdgeObjective& obj = *out.objective;
        std::vector<EvaluatedPoint>& evaluated = out.evaluated;
        const bool keep_points = stage + 1 < n_stages && run.registration.candidates > 1;
        BatchObjective batch = refuse_flat_objective(
            [&obj, &evaluated, keep_points](const std::vector<Eigen::VectorXd>& xs) {
              std::vector<double> values = obj.evaluate(xs);
              if (keep_points)
                for (std::size_t i = 0; i < xs.size(); ++i) evaluated.push_back({obj.model_transform(xs[i]), values[i]});
              return values;
            },
            "stage " + std::to_string(stage + 1) + " (scale " + number_text(scale) + ", loss '" + run.loss.name + "')");
        GenerationStatus status;
        status.stage = static_cast<int>(stage) + 1;
        status.stages = static_cast<int>(n_stages);
        status.starts = of_starts;
        status.scale = scale;
        // The budget the ETA is measured against: what the stage's optimizer declares of one (0: none).
        for (const char* key : {"max_generations", "max_iterations"})
          if (stage_optimizer.params.has(key)) status.max_generations = stage_optimizer.params.get_int(key);
        if (stage_optimizer.params.has("max_evaluations"))
          status.max_evaluations = stage_optimizer.params.get_int("max_evaluations");
        bool line_drawn = false;
        auto on_generation = [&](const GenerationReport& r) {
          GenerationRow row{static_cast<int>(stage), r, r.best_x.head<6>().cwiseProduct(half_range)};
          rows.push_back(row);
          if (options.quiet) return;
          status.generation = r.generation;
          status.evaluations = r.evaluations;
          status.best = r.best_value;
          status.mean = r.mean_value;
          status.sigma = r.sigma;
          status.elapsed_s = seconds_since(t_stage);
          log << (options.progress_terminal ? generation_terminal_line(status) : generation_log_line(status))
              << std::flush;
          line_drawn = options.progress_terminal;
        };
        OptimizerResult result = optimizer->minimize(batch, Eigen::VectorXd::Zero(6), on_generation);
        if (line_drawn) log << kEraseLine;  // the stage's summary line replaces its progress line
        record.wall_time_s += seconds_since(t_stage);
        record.pivot_model_mm = out.objective->pivot_model_mm();
        // Keep the centre if the optimizer did not beat it (a local method can stop on a worse point).
        const double centre_value = out.objective->evaluate({Eigen::VectorXd::Zero(6)})[0];
        const bool improved = result.best_x.size() == 6 && result.best_value <= centre_value;
        record.best_unit = improved ? TransformParams(result.best_x.head<6>()) : TransformParams::Zero();
        if (improved) out.T_result = out.objective->model_transform(result.best_x);
        const long evaluations_before = record.result.evaluations;
        const int generations_before = record.result.generations;
        record.result = result;
        record.result.evaluations += evaluations_before;
        record.result.generations += generations_before;
        record.stage_loss = std::min(result.best_value, centre_value);
        const std::string faces = faces_text(record.best_unit, run.registration.face_fraction);
        log << label << (attempt > 0 ? " (recentred " + std::to_string(attempt) + ")" : "") << " done: "
            << stop_reason_name(result.stop_reason) << " (" << result.message << "), " << result.evaluations
            << " evaluations, " << number_text(record.wall_time_s, 3) << " s, loss " << number_text(record.stage_loss, 8)
            << (faces.empty() ? "" : ", at a face of its box (" + faces + ")") << "\n";
        if (faces.empty() || attempt >= run.registration.face_recentres) break;
        record.recentres = attempt + 1;
      }
      return out;
    };
    // Every start runs the whole stage; the lowest loss at this stage's scale wins, and its points give the next
    // stage's starts. The record sums the work of every start.
    StageRun best;
    long evaluations_all = 0;
    int generations_all = 0;
    double wall_all = 0;
    std::vector<double> start_losses;
    for (std::size_t i = 0; i < starts.size(); ++i) {
      StageRun r = run_stage_from(starts[i], i, starts.size());
      evaluations_all += r.record.result.evaluations;
      generations_all += r.record.result.generations;
      wall_all += r.record.wall_time_s;
      start_losses.push_back(r.record.stage_loss);
      if (!best.objective || r.record.stage_loss < best.record.stage_loss) best = std::move(r);
    }
    best.record.result.evaluations = evaluations_all;
    best.record.result.generations = generations_all;
    best.record.wall_time_s = wall_all;
    best.record.start_losses = start_losses;
    T_current = best.T_result;
    if (stage + 1 < n_stages) {
      // Starts for the next stage: its winner first, then the best points no one inside another's next-stage box.
      best.evaluated.push_back({T_current, best.record.stage_loss});
      const TransformParams separation = stage_half_range(run.registration, stage + 1);
      starts.clear();
      for (const auto& p : distinct_best_points(std::move(best.evaluated), static_cast<std::size_t>(run.registration.candidates),
                                                best.objective->pivot_model_mm(), separation))
        starts.push_back(p.T_world_model);
      if (starts.empty()) starts.push_back(T_current);
    }
    stages.push_back(best.record);
    last_objective = std::move(best.objective);
    last_camera = camera_s;
  }
  // The quality report and the overlays look at the mesh itself, not a stage's simplification of it.
  if (!stage_meshes.empty()) in.renderer->set_mesh(*in.mesh);
  // Both losses at the finest stage's scale, so they can be compared (each stage's loss is at its own scale).
  loss_initial = last_objective->evaluate_transform(T_initial);

  // The joint refinement of the model with the hand-eye X and the time offset. Everything after it (the loss, the
  // uncertainty, the frame scores, the overlays) sees the cameras it refined.
  SequenceSettings cameras = seq;  // the hand-eye X and pose_start_time_s the result holds with (refined or not)
  std::unique_ptr<CameraRefinementResult> refinement;
  std::unique_ptr<EdgeObjective> model_only_objective;  // the config's cameras, for the initial overlays
  if (run.registration.refine != "model") {
    const int refine_stage = static_cast<int>(n_stages) + 1;
    // generations.csv's d_* columns: the refinement's model part (its box's first six coordinates, always the
    // model's), about the model-only result and its own pivot.
    TransformParams refine_half;
    refine_half << Eigen::Vector3d::Constant(run.registration.refine_rotation_bound_rad),
        Eigen::Vector3d::Constant(run.registration.refine_translation_bound_mm);
    auto on_generation = [&](const GenerationReport& r) {
      GenerationRow row{refine_stage - 1, r, r.best_x.head<6>().cwiseProduct(refine_half)};
      rows.push_back(row);
      if (options.quiet || r.generation % 10 != 0) return;
      log << "refinement: generation " << r.generation << ", " << r.evaluations << " evaluations, best "
          << number_text(r.best_value, 8) << ", sigma " << number_text(r.sigma, 3) << "\n" << std::flush;
    };
    refinement = std::make_unique<CameraRefinementResult>(refine_cameras(run, registry, in, T_current, log, on_generation));
    const CameraRefinementResult& r = *refinement;
    log << "refinement done: " << stop_reason_name(r.result.stop_reason) << ", " << r.result.evaluations
        << " evaluations, " << number_text(r.wall_time_s, 3) << " s, loss " << number_text(r.loss_before, 8) << " -> "
        << number_text(r.loss_after, 8) << "\n";
    for (int i = 6; i < kJointParams; ++i)
      if (r.searched[i])
        log << "  " << joint_param_name(i) << " " << number_text(joint_param_display(i, r.best[i]), 4) << " +- "
            << number_text(joint_param_display(i, r.sigma[i]), 3) << " " << joint_param_unit(i) << "\n";
    cameras.hand_eye = r.applied.hand_eye;
    cameras.pose_start_time_s += r.applied.time_offset_s;
    T_current = r.applied.T_world_model;
    for (std::size_t k = 0; k < keyframes.size(); ++k)
      in.T_world_camera[k] = camera_pose_from_robot(cameras.hand_eye, in.pose_log->at(cameras.frame_time_s(keyframes[k])));
    model_only_objective = std::move(last_objective);
    last_objective = make_stage_objective(run, in, n_stages - 1, T_current, stages.back().half_range);
  }
  loss_final = last_objective->evaluate_transform(T_current);

  // The quality report: how well the loss pins the result down, how every frame aligns, and the verdict.
  const auto t_quality = Clock::now();
  std::unique_ptr<UncertaintyEstimate> uncertainty;
  if (run.quality.uncertainty) {
    UncertaintySettings us;
    us.tiles = run.quality.uncertainty_tiles;
    us.step = stages.back().half_range * run.quality.uncertainty_step;
    us.threads = run.threads;
    us.edge_error = in.edge_error;
    uncertainty = std::make_unique<UncertaintyEstimate>(estimate_uncertainty(*last_objective, *last_camera, T_current, us));
  }
  std::unique_ptr<FrameScores> frame_scores;
  if (run.quality.frame_scores) {
    std::vector<int> frames;
    std::vector<Eigen::Isometry3d> frame_poses;
    for (int f = 0; f < in.num_frames; f += run.quality.frame_stride) {
      frames.push_back(f);
      frame_poses.push_back(camera_pose_from_robot(cameras.hand_eye, in.pose_log->at(cameras.frame_time_s(f))));
    }
    ObjectiveLabels frame_labels = objective_labels(run);
    frame_labels.loss = run.quality.frame_loss;
    frame_scores = std::make_unique<FrameScores>(score_frames(
        *in.renderer, in.frame_loss ? *in.frame_loss : *in.loss, in.camera, in.mask, run.edges, in.domain,
        {run.quality.frame_scale, run.quality.frame_tolerance_deg, run.quality.frame_tolerance_mm}, frames, keyframes,
        frame_poses, [&](int f) { return frame_target_image(run, in, f); }, T_current, run.threads, frame_labels));
    frame_scores->loss_name = run.quality.frame_loss;
    frame_scores->in_verdict = run.quality.frame_loss_in_verdict;
  }
  std::vector<StageOutcome> outcomes;
  for (std::size_t i = 0; i < stages.size(); ++i)
    outcomes.push_back({static_cast<int>(i + 1), stages[i].scale, stages[i].width_px, stages[i].height_px,
                        stages[i].best_unit, stages[i].recentres, stop_reason_name(stages[i].result.stop_reason)});
  Verdict verdict = judge_registration(outcomes, uncertainty.get(), frame_scores.get(), loss_initial, loss_final,
                                       run.registration, run.quality);
  if (refinement) {
    // A refined parameter at a face of its box was stopped by the box, not by the loss: the truth may lie beyond.
    std::string faces;
    for (int i = 0; i < kJointParams; ++i)
      if (refinement->searched[i] && refinement->half_range[i] > 0 &&
          std::abs(refinement->best[i]) > run.registration.face_fraction * refinement->half_range[i])
        faces += (faces.empty() ? "" : ", ") + joint_param_name(i);
    if (!faces.empty()) {
      const bool time_clamped = refinement->searched[12] &&
                                refinement->half_range[12] < run.registration.refine_time_bound_s &&
                                faces.find("time_offset") != std::string::npos;
      verdict.findings.push_back(
          {"refinement_at_face", "the refinement ended at a face of its box (" + faces + "): " +
                                     (time_clamped ? "the pose log's coverage of the first and last frames limits the "
                                                     "time offset; check the sync it started from"
                                                   : "widen registration.refine_*_bound_* or check the calibration "
                                                     "and sync it started from")});
      verdict.status = "check";
    }
  }
  const double quality_time_s = seconds_since(t_quality);
  log << "verdict: " << verdict.status << "\n";
  for (const auto& f : verdict.findings) log << "  " << f.kind << ": " << f.text << "\n";
  if (uncertainty && uncertainty->positive_definite) {
    log << "uncertainty (1σ):";
    for (int i = 0; i < 6; ++i)
      log << " " << transform_param_name(i) << " " << number_text(transform_param_display(i, uncertainty->sigma[i]), 3)
          << (i < 3 ? " deg" : " mm");
    log << ", vertices " << number_text(vertex_displacement_sigma_mm(*in.mesh, uncertainty->pivot_model_mm, uncertainty->covariance), 3)
        << " mm RMS\n";
  }
  const double wall_time_s = seconds_since(t_start);

  // result.yaml: the transform, how it was found, and everything needed to reproduce it.
  YAML::Node result = run_provenance_yaml(run);
  result["final_transform"] = transform_yaml(T_current);
  result["initial_transform"] = transform_yaml(T_initial);
  result["loss_scale"] = stages.back().scale;
  result["loss_initial"] = loss_initial;
  result["loss_final"] = loss_final;
  result["domain"] = feature_domain_name(in.domain);
  long evaluations = 0;
  int generations = 0;
  for (const auto& s : stages) {
    YAML::Node n;
    n["scale"] = s.scale;
    n["optimizer"] = s.optimizer;
    n["rotation_bound_rad"] = s.half_range[0];
    n["translation_bound_mm"] = s.half_range[3];
    n["generations"] = s.result.generations;
    n["evaluations"] = s.result.evaluations;
    n["best_loss"] = s.result.best_value;
    n["stop_reason"] = stop_reason_name(s.result.stop_reason);
    n["message"] = s.result.message;
    n["wall_time_s"] = s.wall_time_s;
    n["image_px"] = std::vector<int>{s.width_px, s.height_px};
    n["image_px"].SetStyle(YAML::EmitterStyle::Flow);
    n["result_in_box"] = std::vector<double>(s.best_unit.data(), s.best_unit.data() + 6);
    n["result_in_box"].SetStyle(YAML::EmitterStyle::Flow);
    n["recentres"] = s.recentres;
    n["start_losses"] = flow_list(s.start_losses);
    n["pivot_model_mm"] = flow_list({s.pivot_model_mm.x(), s.pivot_model_mm.y(), s.pivot_model_mm.z()});
    n["nonfinite_values"] = s.result.n_nonfinite;
    n["optimizer_runs"] = static_cast<long>(std::max<std::size_t>(1, s.result.restarts.size()));
    result["stages"].push_back(n);
    evaluations += s.result.evaluations;
    generations += s.result.generations;
  }
  result["generations"] = generations;
  result["evaluations"] = evaluations;
  result["keyframe_renders"] = evaluations * static_cast<long>(keyframes.size());
  result["wall_time_s"] = wall_time_s;
  result["keyframes"] = keyframes;
  result["keyframes"].SetStyle(YAML::EmitterStyle::Flow);
  result["verdict"] = verdict_yaml(verdict);
  if (uncertainty) result["uncertainty"] = uncertainty_yaml(*uncertainty, *in.mesh);
  if (frame_scores) result["frame_scores"] = frame_scores_yaml(*frame_scores);
  if (refinement) result["refinement"] = refinement_yaml(*refinement, seq);
  result["quality_time_s"] = quality_time_s;
  result["config"] = resolved_config_yaml(run);
  AtomicFile result_file(join_path(staged.path(), "result.yaml"));
  result_file.write(std::string("# c3reg registration result. final_transform is T_world_model (mm, rad; "
                                "params in C3VD's modelTransform convention).\n") +
                    yaml_text(result));  // valid UTF-8 whatever bytes the paths hold
  result_file.commit();

  std::ostringstream csv;
  // d_*: the best point so far relative to its stage's centre (the previous stage's result).
  csv << "stage,generation,evaluations,best_loss,mean_loss,sigma,d_alpha_rad,d_beta_rad,d_gamma_rad,d_tx_mm,d_ty_mm,d_tz_mm\n";
  csv << std::setprecision(10);
  for (const auto& r : rows) {
    csv << r.stage + 1 << "," << r.report.generation << "," << r.report.evaluations << "," << r.report.best_value
        << "," << r.report.mean_value << "," << r.report.sigma;
    for (int i = 0; i < 6; ++i) csv << "," << r.delta_params[i];
    csv << "\n";
  }
  AtomicFile csv_file(join_path(staged.path(), "generations.csv"));
  csv_file.write(csv.str());
  csv_file.commit();

  if (frame_scores) {
    AtomicFile scores_file(join_path(staged.path(), "frame_scores.csv"));
    scores_file.write(frame_scores_csv(*frame_scores));
    scores_file.commit();
    write_image(join_path(staged.path(), "frame_scores.png"), frame_scores_chart(*frame_scores, frame_scores->loss_name));
  }

  if (run.registration.write_overlays && last_objective) {
    make_dirs(join_path(staged.path(), "overlays"));
    RenderResult render;
    KeyframeFeatures rendered;
    for (std::size_t k = 0; k < keyframes.size(); ++k) {
      // Edges of the target at the last stage's scale (green) against the render (magenta); white where both.
      KeyframeFeatures target;
      last_objective->target_features(last_objective->keyframes()[k].target_image, kNeedEdges, &target);
      for (int which = 0; which < 2; ++which) {
        // T_initial holds with the config's cameras, the result with the refined ones (if refined).
        const EdgeObjective& drawn = which == 0 && model_only_objective ? *model_only_objective : *last_objective;
        drawn.render_keyframe(which == 0 ? T_initial : T_current, k, &render, &rendered);
        char name[64];
        std::snprintf(name, sizeof name, "keyframe_%04d_%s.png", keyframes[k], which == 0 ? "initial" : "final");
        write_image(join_path(join_path(staged.path(), "overlays"), name), overlay_image(rgb[k], target, rendered));
      }
    }
  }
  staged.commit();
  log << "wrote " << staged.final_path() << "/result.yaml (" << evaluations << " evaluations, " << number_text(wall_time_s, 4)
      << " s)\n";
  return T_current;
}

}  // namespace c3reg
