// A set of synthetic sequences, one phantom and one recording per seed.
#include "c3reg/synth/synth_set.h"

#include <cstdio>
#include <filesystem>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/mesh.h"
#include "c3reg/synth/phantom.h"

namespace c3reg::synth {

namespace {
std::string scale_text(double scale) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", scale);
  return text;
}
}  // namespace

std::string synth_set_sequence_dir(const std::string& data_dir, const SynthSetSettings& s, int i) {
  const std::string set = s.trajectory + "-" + std::to_string(s.frames) + "f-x" + scale_text(s.image_scale) + "-" +
                          s.texture;
  return join_path(join_path(data_dir, set), "seed" + std::to_string(s.first_seed + i));
}

std::string make_synth_sequence(const std::string& data_dir, const SynthSetSettings& s, int i, const Registry& registry,
                                std::ostream& log) {
  if (s.count < 1) fail("synth set: count = " + std::to_string(s.count) + ", expected at least 1");
  if (i < 0 || i >= s.count)
    fail("synth set: sequence " + std::to_string(i) + " is not one of the set's " + std::to_string(s.count));
  const TrajectoryType trajectory = trajectory_from_name(s.trajectory);
  const long seed = s.first_seed + i;
  SequenceSynthSettings q;
  const double length_mm = s.phantom_length_mm > 0 ? s.phantom_length_mm
                                                   : 150.0 + q.speed_mm_s * s.frames / q.frame_rate_hz;
  const std::string dir = synth_set_sequence_dir(data_dir, s, i);
  const std::string config = join_path(dir, "config.yaml");
  if (std::filesystem::exists(join_path(dir, "gt.yaml"))) return config;
  // The phantom depends on the seed and length only: every trajectory and texture of a seed shares it. Two makers
  // of one phantom at once (Slurm tasks of two trajectories) each write it whole and rename it into place.
  const std::string phantoms = join_path(data_dir, "phantoms");
  const std::string phantom = join_path(phantoms, "phantom-seed" + std::to_string(seed) + "-" +
                                                      scale_text(length_mm) + "mm.obj");
  if (!std::filesystem::exists(phantom)) {
    make_dirs(phantoms);
    PhantomSettings ps;
    ps.seed = static_cast<uint64_t>(seed);
    ps.length_mm = length_mm;
    save_obj(make_colon_phantom(ps), phantom);
  }
  q.mesh_path = phantom;
  q.out_dir = dir;
  q.overwrite = true;  // only a sequence without gt.yaml gets here: an interrupted one is made anew
  q.trajectory = trajectory;
  q.frames = s.frames;
  q.seed = static_cast<uint64_t>(seed);
  q.texture = s.texture;
  q.image_scale = s.image_scale;
  log << "synth set: sequence " << i + 1 << "/" << s.count << " (seed " << seed << ") -> " << dir << "\n" << std::flush;
  std::ostringstream quiet;
  synthesize_sequence(q, registry, quiet);
  return config;
}

std::vector<std::string> make_synth_set(const std::string& data_dir, const SynthSetSettings& s,
                                        const Registry& registry, std::ostream& log) {
  if (s.count < 1) fail("synth set: count = " + std::to_string(s.count) + ", expected at least 1");
  trajectory_from_name(s.trajectory);  // a bad name is refused before any sequence is made
  std::vector<std::string> configs;
  for (int i = 0; i < s.count; ++i) configs.push_back(make_synth_sequence(data_dir, s, i, registry, log));
  return configs;
}

}  // namespace c3reg::synth
