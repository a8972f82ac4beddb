// `c3reg bench keyframe`: times one keyframe evaluation (render + edges + loss) on any mesh, so anyone can
// measure their own case. Prints medians over repetitions with the machine.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "c3reg/edge_objective.h"
#include "c3reg/error.h"
#include "c3reg/machine.h"
#include "c3reg/mesh.h"
#include "c3reg/mesh_simplify.h"
#include "c3reg/run_config.h"
#include "c3reg/synth/trajectory.h"
#include "commands.h"
#include "common_flags.h"
#include "result_fields.h"

namespace c3reg_app {

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
}  // namespace

void add_bench_commands(CLI::App& app, Action* action) {
  auto* bench = app.add_subcommand("bench", "Speed measurements, and comparing benchmark results");
  bench->require_subcommand(1);
  add_bench_compare_command(*bench, action);
  auto* kf = bench->add_subcommand("keyframe", "Time one keyframe evaluation: render + edges + loss");
  struct Args {
    std::string mesh, centerline, loss = "edge_product", renderer = "embree";
    double scale = 1, simplify_px = 0;
    int repetitions = 20;
    bool json = false;
    std::vector<std::string> plugin_paths;
  };
  auto a = std::make_shared<Args>();
  kf->add_option("--mesh", a->mesh, "Mesh (OBJ, mm)")->required();
  kf->add_option("--centerline", a->centerline, "Lumen centreline (default: estimated from the mesh)");
  kf->add_option("--scale", a->scale, "Image scale (1 = 1350x1080)")->capture_default_str()->check(CLI::Range(0.01, 1.0));
  kf->add_option("--loss", a->loss, "Loss component")->capture_default_str();
  kf->add_option("--renderer", a->renderer, "Renderer component")->capture_default_str();
  kf->add_option("--repetitions", a->repetitions, "Timed repetitions")->capture_default_str()->check(CLI::Range(1, 100000));
  add_plugin_path_flag(kf, &a->plugin_paths);
  add_json_flag(kf, &a->json);
  kf->add_option("--simplify-px", a->simplify_px,
                 "Also time a mesh simplified so that surfaces move by at most this many px at the nearest depth, "
                 "alternating with the full mesh, and compare their edges and losses (0 = off)")
      ->capture_default_str()->check(CLI::Range(0.0, 100.0));
  kf->callback([action, a]() {
    *action = [a]() {
      using Clock = std::chrono::steady_clock;
      c3reg::Registry& registry = loaded_registry(a->plugin_paths);
      std::shared_ptr<const c3reg::CameraModel> full(
          registry.create<c3reg::CameraModel>("omni", c3reg::default_params(registry.require(c3reg::ComponentKind::Camera, "omni"))));
      auto camera = a->scale == 1 ? full : std::make_shared<c3reg::ScaledCamera>(full, a->scale);
      auto make_renderer = [&]() {
        return registry.create<c3reg::Renderer>(
            a->renderer, c3reg::default_params(registry.require(c3reg::ComponentKind::Renderer, a->renderer)));
      };
      auto renderer = make_renderer();
      auto loss = registry.create<c3reg::Loss>(a->loss, c3reg::default_params(registry.require(c3reg::ComponentKind::Loss, a->loss)));
      c3reg::Mesh mesh = c3reg::load_obj(a->mesh);
      auto t_build = Clock::now();
      renderer->set_mesh(mesh);
      double build_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_build).count();
      const Eigen::Isometry3d pose = c3reg::synth::pose_down_lumen(mesh, a->centerline);
      // A target from the true pose, a candidate slightly off: the timing is of the real work, not a shortcut.
      c3reg::RayTable rays = c3reg::make_ray_table(*camera, cv::Mat());
      c3reg::RenderResult target_render;
      renderer->render(rays, pose, c3reg::kRenderDepth, &target_render);
      const c3reg::EdgeSettings edges;  // the config's defaults (setting_binding.h)
      const c3reg::ObjectiveLabels labels{a->renderer, a->loss, {}};
      const c3reg::RegistrationSettings bounds;
      c3reg::TransformParams half;
      half << Eigen::Vector3d::Constant(bounds.rotation_bound_rad), Eigen::Vector3d::Constant(bounds.translation_bound_mm);
      c3reg::EdgeObjective objective(*renderer, *loss, *camera, cv::Mat(), edges, {pose}, {target_render.depth_mm},
                                     Eigen::Isometry3d::Identity(), half, 0, c3reg::FeatureDomain::Depth,
                                     c3reg::RotationPivot::KeyframeCameras, labels);
      Eigen::VectorXd x = Eigen::VectorXd::Constant(6, 0.05);
      std::vector<double> eval_ms, render_ms;
      c3reg::RenderResult r;
      objective.evaluate({x});  // warm-up: buffers allocated once, as in a registration
      renderer->render(rays, pose, c3reg::kRenderDepth, &r);

      // The simplified mesh, rendered by a renderer of its own against the same target (of the full mesh).
      c3reg::SimplifiedMesh simplified;
      std::unique_ptr<c3reg::Renderer> simple_renderer;
      std::unique_ptr<c3reg::EdgeObjective> simple_objective;
      std::vector<double> simple_eval_ms;
      if (a->simplify_px > 0) {
        const double nearest = c3reg::nearest_depth_mm({target_render.depth_mm});
        const double error_mm = c3reg::simplification_error_mm(*camera, nearest, a->simplify_px);
        simplified = c3reg::simplify_mesh(mesh, error_mm);
        simple_renderer = make_renderer();
        simple_renderer->set_mesh(simplified.mesh);
        simple_objective = std::make_unique<c3reg::EdgeObjective>(*simple_renderer, *loss, *camera, cv::Mat(), edges,
                                                                  std::vector<Eigen::Isometry3d>{pose},
                                                                  std::vector<cv::Mat>{target_render.depth_mm},
                                                                  Eigen::Isometry3d::Identity(), half, 0, c3reg::FeatureDomain::Depth,
                                     c3reg::RotationPivot::KeyframeCameras, labels);
        simple_objective->evaluate({x});
        if (!a->json)
          std::printf("simplified: %zu triangles (%.4g of the mesh), bound %.4g mm (%g px at the nearest depth %.3g mm), "
                    "reported error %.4g mm\n",
                    simplified.mesh.triangle_count(), double(simplified.mesh.triangle_count()) / mesh.triangle_count(),
                    error_mm, a->simplify_px, nearest, simplified.error_mm);
      }
      for (int i = 0; i < a->repetitions; ++i) {
        auto t0 = Clock::now();
        objective.evaluate({x});
        auto t1 = Clock::now();
        renderer->render(rays, pose, c3reg::kRenderDepth, &r);
        auto t2 = Clock::now();
        eval_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        render_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        if (simple_objective) {
          auto t3 = Clock::now();
          simple_objective->evaluate({x});
          simple_eval_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t3).count());
        }
      }
      std::size_t active = std::count(rays.active.begin(), rays.active.end(), 1);
      double e = median(eval_ms), rm = median(render_ms);
      const std::string machine = c3reg::machine_summary();  // reads /proc: once
      ResultFields out;
      out.text("machine", machine);
      out.text("mesh", a->mesh);
      out.text("renderer", a->renderer);
      out.count("width_px", camera->width_px());
      out.count("height_px", camera->height_px());
      out.number("scale", a->scale, 4);
      out.count("rays", static_cast<long>(active));
      out.number("keyframe_eval_ms", e, 3);
      out.number("render_ms", rm, 3);
      out.number("rays_per_second", active / (rm / 1000.0), 0);
      out.count("repetitions", a->repetitions);
      out.count("triangles", static_cast<long>(mesh.triangle_count()));
      out.number("bvh_build_ms", build_ms, 1);
      if (!a->json) {
        std::printf("machine: %s\nmesh: %s (%zu triangles)\nrenderer: %s, set_mesh %.1f ms\n"
                    "image: %dx%d (scale %g), %zu rays\n",
                    machine.c_str(), a->mesh.c_str(), mesh.triangle_count(), a->renderer.c_str(), build_ms,
                    camera->width_px(), camera->height_px(), a->scale, active);
        std::printf("keyframe_eval_ms: %.3f\nrender_ms: %.3f\nrays_per_second: %.3g\nrepetitions: %d (medians)\n", e, rm,
                    active / (rm / 1000.0), a->repetitions);
        std::printf("triangles: %zu\nbvh_build_ms: %.1f\n", mesh.triangle_count(), build_ms);
      }
      if (simple_objective) {
        // How far the simplification moved what the loss sees, at the candidate and at the true pose.
        for (const Eigen::VectorXd& at : {x, Eigen::VectorXd::Zero(6).eval()}) {
          c3reg::RenderResult full_render, simple_render;
          c3reg::KeyframeFeatures full_features, simple_features;
          objective.render_keyframe(objective.model_transform(at), 0, &full_render, &full_features);
          simple_objective->render_keyframe(objective.model_transform(at), 0, &simple_render, &simple_features);
          const int full_edges = cv::countNonZero(full_features.edges);
          const int differing = cv::countNonZero(full_features.edges != simple_features.edges);
          const double full_loss = objective.evaluate({at})[0], simple_loss = simple_objective->evaluate({at})[0];
          const std::string where = at.isZero() ? "true_pose" : "candidate";
          out.number("loss_full_at_" + where, full_loss, 8);
          out.number("loss_simplified_at_" + where, simple_loss, 8);
          out.count("edge_pixels_full_at_" + where, full_edges);
          out.count("edge_pixels_differing_at_" + where, differing);
          if (!a->json)
            std::printf("at x = %s: loss %.8f full, %.8f simplified; edge pixels %d full, %d differ\n",
                        at.isZero() ? "0 (true pose)" : "0.05 (candidate)", full_loss, simple_loss, full_edges,
                        differing);
        }
        out.count("simplified_triangles", static_cast<long>(simplified.mesh.triangle_count()));
        out.number("simplified_keyframe_eval_ms", median(simple_eval_ms), 3);
        if (!a->json)
          std::printf("simplified_keyframe_eval_ms: %.3f (%.3f of the full mesh's, alternating runs)\n",
                      median(simple_eval_ms), median(simple_eval_ms) / e);
      }
      if (a->json) out.print(stdout, true);
      return 0;
    };
  });
}

}  // namespace c3reg_app
