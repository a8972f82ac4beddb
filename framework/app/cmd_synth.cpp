// `c3reg synth phantom` and `c3reg synth sequence`: the test data c3reg makes for itself.
#include <chrono>
#include <iostream>

#include "c3reg/error.h"
#include "c3reg/frame_source.h"
#include "c3reg/mesh.h"
#include "c3reg/output_folder.h"
#include "c3reg/synth/phantom.h"
#include "c3reg/synth/sequence.h"
#include "c3reg/synth/synth_set.h"
#include "c3reg/video_writer.h"
#include "commands.h"
#include "common_flags.h"

namespace c3reg_app {

void add_synth_commands(CLI::App& app, Action* action) {
  auto* synth = app.add_subcommand("synth", "Make synthetic test data: colon phantoms and sequences with ground truth");
  synth->require_subcommand(1);

  auto* phantom = synth->add_subcommand("phantom", "A procedural colon segment (OBJ, mm): folds, teniae, polyp, relief");
  struct PhantomArgs {
    std::string out;
    long seed = 1;
    double length_mm = 150;
    bool overwrite = false;
  };
  auto pa = std::make_shared<PhantomArgs>();
  phantom->add_option("--out", pa->out, "Output OBJ file")->required();
  add_seed_flag(phantom, &pa->seed);
  add_overwrite_flag(phantom, &pa->overwrite);
  phantom->add_option("--length", pa->length_mm, "Length along the centreline (mm)")->capture_default_str()->check(CLI::Range(40.0, 2000.0));
  phantom->callback([action, pa]() {
    *action = [pa]() {
      // Refused before the work, not after: an existing phantom is someone's data until --overwrite says not.
      c3reg::check_output_file_replaceable(pa->out, pa->overwrite, {});
      auto t0 = std::chrono::steady_clock::now();
      c3reg::synth::PhantomSettings s;
      s.seed = static_cast<uint64_t>(pa->seed);
      s.length_mm = pa->length_mm;
      c3reg::Mesh mesh = c3reg::synth::make_colon_phantom(s);
      c3reg::save_obj(mesh, pa->out);
      std::cout << "wrote " << pa->out << ": " << mesh.triangle_count() << " triangles, " << pa->length_mm
                << " mm, seed " << pa->seed << " ("
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s)\n";
      return 0;
    };
  });

  auto* sequence = synth->add_subcommand("sequence", "A synthetic recording with a hidden ground-truth model transform");
  auto sa = std::make_shared<c3reg::synth::SequenceSynthSettings>();
  auto trajectory = std::make_shared<std::string>("moderate");
  auto plugin_paths = std::make_shared<std::vector<std::string>>();
  auto seed = std::make_shared<long>(1);
  sequence->add_option("--mesh", sa->mesh_path, "Tubular mesh (OBJ, mm)")->required();
  sequence->add_option("--centerline", sa->centerline_path, "Lumen centreline, one 'x y z' per line (default: estimated)");
  sequence->add_option("--trajectory", *trajectory, "simple | moderate | complex")->capture_default_str()
      ->check(CLI::IsMember({"simple", "moderate", "complex"}));
  sequence->add_option("--frames", sa->frames, "Number of video frames")->capture_default_str()->check(CLI::Range(1, 100000));
  sequence->add_option("--out", sa->out_dir, "Output folder")->required();
  add_seed_flag(sequence, seed.get());
  sequence->add_option("--texture", sa->texture, "Appearance (mucosa_a, mucosa_b, mucosa_c; heldout is kept for the paper set)")->capture_default_str();
  sequence->add_option("--specular", sa->specular_strength, "Height of the mucosa's highlights (0 = matte)")->capture_default_str()->check(CLI::Range(0.0, 10.0));
  sequence->add_flag("--flat-shading", [sa](std::int64_t) { sa->smooth_shading = false; },
                     "Shade each face with its own normal, as frames were made before 2026-12-22 (default: interpolated "
                     "vertex normals)");
  sequence->add_option("--vignetting", sa->vignetting, "Darkening at the scope mask's rim, as a fraction of the centre's light")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  sequence->add_option("--lens-blur", sa->lens_blur_px, "Lens blur: a Gaussian's sigma in pixels of a 1350 px frame (0 = sharp)")
      ->capture_default_str()->check(CLI::Range(0.0, 20.0));
  sequence->add_flag("--true-depth", sa->write_true_depth,
                     "Also write the render's depth unmodified into depth_true/ (training pairs, scoring a network)");
  sequence->add_flag("--edge-images", sa->write_edge_images,
                     "Also write edges/ (C3VDv3's predicted-edge folder): the depth domain's edges of depth/ at full "
                     "size, 0/255, for registration.domain edges");
  sequence->add_option("--fps", sa->frame_rate_hz, "Video frame rate (Hz)")->capture_default_str()->check(CLI::Range(1.0, 1000.0));
  sequence->add_option("--time-offset", sa->time_offset_s, "Shift of the pose log against the video (s)")->capture_default_str();
  auto handeye_error = std::make_shared<std::vector<double>>(std::vector<double>{0, 0});
  sequence->add_option("--handeye-error", *handeye_error,
                       "DEG,MM: the config's hand-eye X is off from the truth (kept in gt.yaml) by a rotation of DEG "
                       "about a random axis and a translation of MM in a random direction, both in the camera frame")
      ->delimiter(',')->expected(2)->capture_default_str()->check(CLI::Range(0.0, 90.0));
  sequence->add_option("--scale", sa->image_scale, "Image scale (1 = 1350x1080)")->capture_default_str()->check(CLI::Range(0.05, 1.0));
  sequence->add_option("--speed", sa->speed_mm_s, "Camera speed along the lumen (mm/s)")->capture_default_str()->check(CLI::Range(0.1, 100.0));
  sequence->add_option("--stop-go", sa->stop_go_period_s,
                       "Speed varying from 0 to twice --speed, like a robot between poses: its period (s; 0 = constant)")
      ->capture_default_str()->check(CLI::Range(0.0, 1000.0));
  sequence->add_option("--start", sa->start_mm, "Arc length where the camera starts (mm; default from the seed)");
  auto rotation_range = std::make_shared<std::vector<double>>(std::vector<double>{2, 4});
  auto translation_range = std::make_shared<std::vector<double>>(std::vector<double>{2, 4});
  auto pivot = std::make_shared<std::string>("seen");
  sequence->add_option("--perturb-rotation-deg", *rotation_range,
                       "MIN,MAX: each Euler angle of the start is off by a uniform draw in ±[MIN, MAX] deg (0,2.865 is ±0.05 rad)")
      ->delimiter(',')->expected(2)->capture_default_str()->check(CLI::Range(0.0, 45.0));
  sequence->add_option("--perturb-translation-mm", *translation_range,
                       "MIN,MAX: each axis of the start is off by a uniform draw in ±[MIN, MAX] mm")
      ->delimiter(',')->expected(2)->capture_default_str()->check(CLI::Range(0.0, 100.0));
  sequence->add_option("--perturb-about", *pivot,
                       "seen: the start's rotation turns about the centre of the surface the camera sees (what a manual "
                       "alignment gets wrong); origin: about the mesh's origin, however far it lies")
      ->capture_default_str()->check(CLI::IsMember({"seen", "origin"}));
  add_overwrite_flag(sequence, &sa->overwrite);
  add_plugin_path_flag(sequence, plugin_paths.get());
  auto video = std::make_shared<std::string>();
  sequence->add_option("--video", *video,
                       "Also write the frames as one video file (.mkv: FFV1, lossless; .avi: MJPG; .mp4: MPEG-4), "
                       "for sequence.video in place of rgb_folder");
  sequence->callback([action, sa, trajectory, plugin_paths, seed, rotation_range, translation_range, pivot, video,
                      handeye_error]() {
    *action = [sa, trajectory, plugin_paths, seed, rotation_range, translation_range, pivot, video, handeye_error]() {
      c3reg::Registry& registry = loaded_registry(*plugin_paths);
      if (!video->empty())  // a video it could not write is refused before the work
        c3reg::check_video_writable(*video, c3reg::synth::synthetic_frame_size(registry, sa->image_scale),
                                    sa->overwrite);
      for (const auto* range : {rotation_range.get(), translation_range.get()})
        if ((*range)[0] > (*range)[1])
          c3reg::fail("synth sequence: a --perturb-* range is MIN,MAX with MIN <= MAX, not " +
                      c3reg::number_text((*range)[0]) + "," + c3reg::number_text((*range)[1]));
      sa->handeye_error_deg = (*handeye_error)[0];
      sa->handeye_error_mm = (*handeye_error)[1];
      sa->perturb_rotation_min_deg = (*rotation_range)[0];
      sa->perturb_rotation_max_deg = (*rotation_range)[1];
      sa->perturb_translation_min_mm = (*translation_range)[0];
      sa->perturb_translation_max_mm = (*translation_range)[1];
      sa->perturb_pivot = *pivot == "seen" ? c3reg::synth::SequenceSynthSettings::PerturbPivot::SeenRegion
                                           : c3reg::synth::SequenceSynthSettings::PerturbPivot::ModelOrigin;
      sa->trajectory = c3reg::synth::trajectory_from_name(*trajectory);
      sa->seed = static_cast<uint64_t>(*seed);
      c3reg::synth::synthesize_sequence(*sa, registry, std::cout);
      if (!video->empty()) {
        c3reg::SequenceSettings frames;
        frames.dir = sa->out_dir;
        frames.rgb_folder = c3reg::synth::kSynthRgbFolder;
        frames.rgb_pattern = c3reg::synth::kSynthRgbPattern;
        frames.num_frames = sa->frames;
        c3reg::write_video(*video, *c3reg::open_frame_source(frames), sa->frame_rate_hz, sa->overwrite);
        std::cout << "wrote " << *video << ": " << sa->frames << " frames at " << c3reg::number_text(sa->frame_rate_hz)
                  << " Hz (" << c3reg::video_codec_for(*video) << ")\n";
      }
      return 0;
    };
  });

  // The paper's experiment set in one command: what configs/paper/ sweeps make (and find) for themselves.
  auto* set = synth->add_subcommand("set", "A set of synthetic sequences (phantom + recording per seed), as the paper's 10 x 200 frames");
  auto ss = std::make_shared<c3reg::synth::SynthSetSettings>();
  auto set_out = std::make_shared<std::string>();
  auto set_plugins = std::make_shared<std::vector<std::string>>();
  set->add_option("--out", *set_out, "Data folder (each sequence goes in <trajectory>-<frames>f-x<scale>-<texture>/seed<N>)")->required();
  set->add_option("--count", ss->count, "Number of sequences")->capture_default_str()->check(CLI::Range(1, 10000));
  set->add_option("--first-seed", ss->first_seed, "Seed of the first sequence (the next ones count up)")->capture_default_str();
  set->add_option("--frames", ss->frames, "Frames per sequence")->capture_default_str()->check(CLI::Range(1, 100000));
  set->add_option("--trajectory", ss->trajectory, "simple | moderate | complex")->capture_default_str()
      ->check(CLI::IsMember({"simple", "moderate", "complex"}));
  set->add_option("--texture", ss->texture, "Appearance")->capture_default_str();
  set->add_option("--scale", ss->image_scale, "Image scale (1 = 1350x1080)")->capture_default_str()->check(CLI::Range(0.05, 1.0));
  add_plugin_path_flag(set, set_plugins.get());
  set->callback([action, ss, set_out, set_plugins]() {
    *action = [ss, set_out, set_plugins]() {
      auto configs = c3reg::synth::make_synth_set(*set_out, *ss, loaded_registry(*set_plugins), std::cout);
      for (const auto& c : configs) std::cout << c << "\n";
      return 0;
    };
  });
}

}  // namespace c3reg_app
