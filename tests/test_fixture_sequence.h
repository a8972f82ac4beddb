// A small synthetic sequence shared by the end-to-end and bad-input tests, made once per build tree through the
// c3reg program itself (synth phantom, synth sequence). ctest runs test cases as parallel processes: generation is
// staged and renamed, so a second process that loses the race simply uses the first one's folder.
#pragma once

#include <filesystem>
#include <string>

#include "test_helpers.h"

namespace c3reg_test {

// The 130 mm phantom the fixture sequences are made in (test_data/phantom.obj).
inline std::string fixture_phantom_path() {
  const std::string root = std::string(C3REG_BINARY_DIR) + "/test_data";
  if (!std::filesystem::exists(root + "/phantom.obj")) {
    std::filesystem::create_directories(root);
    const std::string tmp = root + "/phantom." + std::to_string(getpid()) + ".obj";
    run_c3reg("synth phantom --out " + tmp + " --seed 7 --length 130");
    std::filesystem::rename(tmp, root + "/phantom.obj");
  }
  return root + "/phantom.obj";
}

// The sequence made with `extra` synth options in test_data/NAME (c3reg synth writes it staged, then renames it).
inline std::string fixture_sequence_dir(const std::string& name, const std::string& extra = "") {
  const std::string seq = std::string(C3REG_BINARY_DIR) + "/test_data/" + name;
  if (std::filesystem::exists(seq + "/gt.yaml")) return seq;
  run_c3reg("synth sequence --mesh " + fixture_phantom_path() +
            " --trajectory moderate --frames 30 --scale 0.25 --seed 7" + extra + " --out " + seq);
  return seq;
}

inline std::string small_sequence_dir() { return fixture_sequence_dir("small_sequence"); }

// The small sequence without the mucosa's highlights: the colour domain's Lambertian render has none, and their
// rims are the frames' strongest edges, so on the small sequence the truth scores little better than the start.
inline std::string matte_sequence_dir() { return fixture_sequence_dir("matte_sequence", " --specular 0"); }

}  // namespace c3reg_test
