// A C3VD working folder (DurrLab/C3VD's layout) made of a c3reg synthetic sequence: the sequence's files linked,
// its config written as the authors' config.ini (matrices column-major).
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "c3reg/error.h"
#include "c3reg/transform.h"
#include "test_helpers.h"

namespace c3reg_test {

inline std::vector<double> doubles(const YAML::Node& n) {
  std::vector<double> out;
  for (const auto& v : n) out.push_back(v.as<double>());
  return out;
}


// Writes folder `dir` from sequence folder `seq`. `drop` leaves a key out of config.ini and `extra` appends lines
// (so tests can break one key); with_mask = false leaves mask.png out, as for a folder still to be masked.
inline std::string write_c3vd_folder(const std::string& seq, const std::string& dir, const std::string& drop = "",
                                     const std::string& extra = "", bool with_mask = true) {
  namespace fs = std::filesystem;
  const YAML::Node cfg = YAML::LoadFile(seq + "/config.yaml");
  fs::create_directories(dir);
  fs::create_symlink(cfg["sequence"]["mesh"].as<std::string>(), dir + "/model.obj");
  fs::copy_file(seq + "/pose.txt", dir + "/pose.txt");
  if (with_mask) fs::copy_file(seq + "/mask.png", dir + "/mask.png");
  fs::create_directory_symlink(seq + "/rgb", dir + "/rgb");
  fs::create_directory_symlink(seq + "/depth", dir + "/depth");
  const YAML::Node cam = cfg["camera"];
  auto column_major = [&](const char* key) {
    return c3reg::number_list_text(c3reg::matrix_column_major(c3reg::isometry_from_row_major(doubles(cfg["sequence"][key]), key)));
  };
  std::ostringstream ini;
  ini << "; C3VD working folder made from a c3reg synthetic sequence\n";
  auto put = [&](const std::string& key, const std::string& value) {
    if (key != drop) ini << key << " = " << value << "\n";
  };
  put("width", cam["width_px"].Scalar());
  put("height", cam["height_px"].Scalar());
  for (const char* k : {"cx", "cy", "a0"}) put(k, cam[k].Scalar());
  put("a1", "0");
  for (const char* k : {"a2", "a3", "a4", "c", "d", "e"}) put(k, cam[k].Scalar());
  put("A_cal", column_major("A_cal"));
  put("B_cal", column_major("B_cal"));
  put("X", column_major("X"));
  put("modelTransform", c3reg::number_list_text(doubles(cfg["sequence"]["initial_transform"])));
  put("poseStartTime", cfg["sequence"]["pose_start_time_s"].Scalar());
  ini << extra;
  write_file(dir + "/config.ini", ini.str());
  return dir;
}

}  // namespace c3reg_test
