// A set of synthetic sequences for an experiment (the paper's "10 synthetic video sequences, each composed of 200
// frames"): sequence i is a phantom and a recording of seed first_seed + i, in a folder named by its settings, so
// two experiments that ask for the same sequences share them and a setting never reuses another's data.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "c3reg/plugin.h"
#include "c3reg/synth/sequence.h"

namespace c3reg::synth {

struct SynthSetSettings {
  int count = 10;
  long first_seed = 101;  // away from the seeds tests and benchmarks use
  int frames = 200;
  std::string trajectory = "moderate";
  std::string texture = "heldout";  // the appearance no other config uses
  double image_scale = 1;
  double phantom_length_mm = 0;  // 0 = long enough for the frames: 150 mm plus the camera's travel
};

// Folder of sequence i inside data_dir (made or not): <trajectory>-<frames>f-x<scale>-<texture>/seed<seed>.
std::string synth_set_sequence_dir(const std::string& data_dir, const SynthSetSettings& settings, int i);

// Makes sequence i of the set unless it is there (whole) already; returns its config.yaml.
std::string make_synth_sequence(const std::string& data_dir, const SynthSetSettings& settings, int i,
                                const Registry& registry, std::ostream& log);
// Makes whatever sequence of the set is missing (each appears whole or not at all) and returns every sequence's
// config.yaml, in order. Existing sequences are kept, so an interrupted set resumes.
std::vector<std::string> make_synth_set(const std::string& data_dir, const SynthSetSettings& settings,
                                        const Registry& registry, std::ostream& log);

}  // namespace c3reg::synth
