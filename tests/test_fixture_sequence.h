// Small synthetic sequences shared by the end-to-end and bad-input tests, made once per build of the c3reg program
// through the program itself (synth phantom, synth sequence). ctest runs test cases as parallel processes:
// generation is staged and renamed, so a second process that loses the race simply uses the first one's folder.
#pragma once

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "test_helpers.h"

namespace c3reg_test {

// Where this build's fixtures live: a folder named after the programs that make them, the c3reg program, the core
// library and the plugins (synth renders through the embree plugin), by each file's size and modification time.
// The fixtures are their output, so one made by an earlier build is stale, and a test that reads it tests the old
// code: a change to synth's shading once passed the whole suite here on frames made before it, and failed on a
// fresh clone. Each rebuild of any of them makes a new folder (the sequences take seconds); the earlier builds'
// fixtures-* folders are removed. Computed once per process; every process of one ctest run sees the same files,
// hence the same folder.
inline const std::string& fixture_root() {
  static const std::string root = [] {
    namespace fs = std::filesystem;
    const fs::path data = fs::path(C3REG_BINARY_DIR) / "test_data";
    std::vector<std::string> makers = {std::string(C3REG_BINARY_DIR) + "/bin/c3reg",
                                       std::string(C3REG_BINARY_DIR) + "/framework/libc3reg_core.so"};
    std::error_code ignored;  // another process may be removing the same stale folder
    for (const auto& entry : fs::directory_iterator(C3REG_PLUGIN_DIR, ignored))
      if (entry.path().extension() == ".so") makers.push_back(entry.path().string());
    std::sort(makers.begin() + 2, makers.end());
    std::uint64_t hash = 1469598103934665603ull;  // FNV-1a over each file's name, size and mtime
    auto mix = [&](const void* bytes, std::size_t n) {
      for (std::size_t i = 0; i < n; ++i) hash = (hash ^ static_cast<const unsigned char*>(bytes)[i]) * 1099511628211ull;
    };
    for (const std::string& file : makers) {
      struct stat st{};
      const long long fields[3] = {::stat(file.c_str(), &st) == 0 ? static_cast<long long>(st.st_size) : -1,
                                   static_cast<long long>(st.st_mtim.tv_sec), static_cast<long long>(st.st_mtim.tv_nsec)};
      mix(file.data(), file.size());
      mix(fields, sizeof fields);
    }
    char stamp[40];
    std::snprintf(stamp, sizeof stamp, "fixtures-%016llx", static_cast<unsigned long long>(hash));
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
