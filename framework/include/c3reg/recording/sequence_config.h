// A recording's sequence config, from either of the two forms a user has: a c3reg YAML config, or the authors'
// C3VD working folder (DIR/config.ini with model.obj, pose.txt, mask.png, rgb/, depth/), read in place.
#pragma once

#include <string>
#include <vector>

#include "c3reg/config.h"

namespace c3reg {

// PATH is a YAML config, a C3VD folder, or that folder's config.ini. A C3VD folder becomes the equivalent YAML
// (`c3reg import c3vd` writes the same text), whose errors name config.ini and its line. Overrides as Config::load.
Config load_sequence_config(const std::string& path, const std::vector<std::string>& overrides);

// The values the preprocessing tools find and hand to the registration.
enum class SequenceValue {
  PoseStartTime,     // sequence.pose_start_time_s (C3VD: poseStartTime), from `c3reg sync`
  InitialTransform,  // sequence.initial_transform (C3VD: modelTransform), from `c3reg align`
};

// Writes VALUE (1 number, or 6 for the transform) into the file `config` was loaded from, in place: every other
// line, comment and key stays as it was, and the file is replaced atomically. Error naming the file when it cannot.
void update_sequence_config(const Config& config, SequenceValue key, const std::vector<double>& value);

}  // namespace c3reg
