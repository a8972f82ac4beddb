// Small synthetic sequences shared by the end-to-end and bad-input tests, made once per build of the c3reg program
// through the program itself (synth phantom, synth sequence). ctest runs test cases as parallel processes:
// generation is staged and renamed, so a second process that loses the race simply uses the first one's folder.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "test_helpers.h"

namespace c3reg_test {

// Where this build's fixtures live: a folder named after the c3reg program's size and modification time. The
// fixtures are the program's output, so one made by an earlier build is stale, and a test that reads it tests the
// old program: a change to synth's shading once passed the whole suite here on frames made before it, and failed
// on a fresh clone. Each relink makes a new folder (the sequences take seconds); the earlier builds' folders are
// removed. Computed once per process; every process of one ctest run sees the same program, hence the same folder.
inline const std::string& fixture_root() {
  static const std::string root = [] {
    namespace fs = std::filesystem;
    const fs::path data = fs::path(C3REG_BINARY_DIR) / "test_data";
    const std::string program = std::string(C3REG_BINARY_DIR) + "/bin/c3reg";
    struct stat st{};
    if (::stat(program.c_str(), &st) != 0) return (data / "fixtures-no-program").string();
    char stamp[96];
    std::snprintf(stamp, sizeof stamp, "fixtures-%llx-%llx.%09ld", static_cast<unsigned long long>(st.st_size),
                  static_cast<unsigned long long>(st.st_mtim.tv_sec), static_cast<long>(st.st_mtim.tv_nsec));
    std::error_code ignored;  // another process may be removing the same stale folder
    for (const auto& entry : fs::directory_iterator(data, ignored)) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("fixtures-", 0) == 0 && name != stamp) fs::remove_all(entry.path(), ignored);
    }
    fs::create_directories(data / stamp);
    return (data / stamp).string();
  }();
  return root;
}

// The 130 mm phantom the fixture sequences are made in.
inline std::string fixture_phantom_path() {
  const std::string path = fixture_root() + "/phantom.obj";
  if (!std::filesystem::exists(path)) {
    const std::string tmp = fixture_root() + "/phantom." + std::to_string(getpid()) + ".obj";
    run_c3reg("synth phantom --out " + tmp + " --seed 7 --length 130");
    std::filesystem::rename(tmp, path);
  }
  return path;
}

// The sequence `synth sequence --mesh PHANTOM SYNTH_ARGS` writes, in the fixtures' folder under NAME.
inline std::string fixture_synth_sequence(const std::string& name, const std::string& synth_args) {
  const std::string seq = fixture_root() + "/" + name;
  if (std::filesystem::exists(seq + "/gt.yaml")) return seq;
  run_c3reg("synth sequence --mesh " + fixture_phantom_path() + " " + synth_args + " --out " + seq);
  return seq;
}

// The small sequence's recipe with `extra` synth options, under NAME.
inline std::string fixture_sequence_dir(const std::string& name, const std::string& extra = "") {
  return fixture_synth_sequence(name, "--trajectory moderate --frames 30 --scale 0.25 --seed 7" + extra);
}

inline std::string small_sequence_dir() { return fixture_sequence_dir("small_sequence"); }

// The small sequence without the mucosa's highlights: the colour domain's Lambertian render has none, and their
// rims are the frames' strongest edges, so on the small sequence the truth scores little better than the start.
inline std::string matte_sequence_dir() { return fixture_sequence_dir("matte_sequence", " --specular 0"); }

}  // namespace c3reg_test
