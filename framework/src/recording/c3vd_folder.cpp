// Reading the authors' config.ini and turning a C3VD working folder into a c3reg config (see c3vd_folder.h).
#include "c3reg/recording/c3vd_folder.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/params.h"
#include "c3reg/stage_schedule.h"
#include "c3reg/transform.h"
#include "../text_fields.h"

namespace c3reg {
namespace {

namespace fs = std::filesystem;

const char* kIniName = "config.ini";

// A key of config.ini: its spellings (the code's first, then the README's), the number of values, whether a
// config.ini must have it, and whether C3VDv3's world input mode (worldInputMode = 1) drops that need: its poses are
// camera poses in the model's frame already, with no hand-eye step and no model transform to find.
struct IniKey {
  std::vector<std::string> names;
  int count;
  bool required;
  bool world_input_drops = false;
};

const std::vector<IniKey>& ini_keys() {
  static const std::vector<IniKey> keys = {
      {{"width"}, 1, true},           {{"height"}, 1, true},          {{"cx"}, 1, true},
      {{"cy"}, 1, true},              {{"a0"}, 1, true},              {{"a1"}, 1, true},
      {{"a2"}, 1, true},              {{"a3"}, 1, true},              {{"a4"}, 1, true},
      {{"c"}, 1, true},               {{"d"}, 1, true},               {{"e"}, 1, true},
      {{"A_cal", "Acal"}, 16, true, true},  {{"B_cal", "Bcal"}, 16, true, true},  {{"X"}, 16, true, true},
      {{"modelTransform"}, 6, true, true},  {{"poseStartTime"}, 1, true},   {{"deltaR"}, 1, false},
      {{"deltaT"}, 1, false},         {{"popSize"}, 1, false},        {{"sigma"}, 1, false},
      {{"K"}, 1, false},              {{"fps"}, 1, false},
      // C3VDv3 (its deformation/utils/config.ini): world input mode, frozen vertices, the mask's and the material's
      // file names.
      {{"worldInputMode"}, 1, false}, {{"disableMeshUpdates"}, 1, false}, {{"mask"}, 1, false},
      {{"materialFile"}, 1, false},
  };
  return keys;
}

const IniKey& key_named(const std::string& name) {
  for (const auto& k : ini_keys())
    if (k.names[0] == name) return k;
  fail("internal error: no config.ini key " + name);
}

std::string ini_path_of(const std::string& folder) { return join_path(folder, kIniName); }

// The values of one key, checked: count and numbers. Throws naming config.ini's line.
class IniReader {
 public:
  explicit IniReader(std::string folder) : path_(ini_path_of(folder)), entries_(read_c3vd_ini(path_)) {
    check_keys();
  }

  bool has(const IniKey& key) const { return find(key) != nullptr; }
  int line(const IniKey& key) const { return find(key)->line; }
  // "FILE:LINE (key)", what Config::where answers for the config keys made from it.
  std::string where(const IniKey& key) const {
    return path_ + ":" + std::to_string(line(key)) + " (" + spelled(key) + ")";
  }

  std::vector<double> numbers(const IniKey& key) const {
    const C3vdIniEntry& e = *find(key);
    const std::string& name = spelled(key);
    if (static_cast<int>(e.values.size()) != key.count)
      fail_at(path_, e.line,
              "'" + name + "' needs " + std::to_string(key.count) + (key.count == 1 ? " value" : " comma-separated values") +
                  ", found " + std::to_string(e.values.size()));
    std::vector<double> out(e.values.size());
    for (std::size_t k = 0; k < e.values.size(); ++k)
      if (!parse_double(e.values[k], &out[k]))
        fail_at(path_, e.line,
                "'" + name + "'" + (key.count == 1 ? "" : " value " + std::to_string(k + 1)) + " ('" + e.values[k] +
                    "') is not a number");
    return out;
  }
  double number(const IniKey& key) const { return numbers(key)[0]; }

  // A file name (mask, materialFile): one non-empty value.
  std::string text(const IniKey& key) const {
    const C3vdIniEntry& e = *find(key);
    if (e.values.size() != 1 || e.values[0].empty())
      fail_at(path_, e.line, "'" + spelled(key) + "' needs one file name, found " + std::to_string(e.values.size()) +
                                 " value" + (e.values.size() == 1 ? " (empty)" : "s"));
    return e.values[0];
  }

  // A 0/1 switch (worldInputMode, disableMeshUpdates); absent is 0.
  bool flag(const IniKey& key) const {
    if (!has(key)) return false;
    const double v = number(key);
    if (v != 0 && v != 1)
      fail_at(path_, line(key), "'" + spelled(key) + "' must be 0 or 1, found " + number_text(v, 17));
    return v == 1;
  }

  int whole_number(const IniKey& key, int min_value) const {
    const double v = number(key);
    if (v != std::floor(v) || v < min_value || v > 1e8)
      fail_at(path_, line(key),
              "'" + spelled(key) + "' must be a whole number >= " + std::to_string(min_value) + ", found " +
                  number_text(v, 17));
    return static_cast<int>(v);
  }

  // A 4x4 in the authors' column-major order, as c3reg's row-major list.
  std::vector<double> matrix_row_major_of(const IniKey& key) const {
    return matrix_row_major(isometry_from_column_major(
        numbers(key), located(path_, line(key), "'" + spelled(key) + "' (4x4, column-major)")));
  }

  const std::string& path() const { return path_; }
  std::string spelled(const IniKey& key) const {
    for (const auto& n : key.names)
      if (entries_.count(n)) return n;
    return key.names[0];
  }

 private:
  const C3vdIniEntry* find(const IniKey& key) const {
    for (const auto& n : key.names) {
      auto it = entries_.find(n);
      if (it != entries_.end()) return &it->second;
    }
    return nullptr;
  }

  void check_keys() const {
    std::vector<std::string> all;
    for (const auto& k : ini_keys()) all.insert(all.end(), k.names.begin(), k.names.end());
    for (const auto& [name, entry] : entries_) {
      if (std::find(all.begin(), all.end(), name) != all.end()) continue;
      const std::string near = nearest_name(name, all);
      fail_at(path_, entry.line,
              "unknown key '" + name + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"));
    }
    for (const auto& k : ini_keys()) {
      int given = 0;
      for (const auto& n : k.names) given += static_cast<int>(entries_.count(n));
      if (given > 1)
        fail_at(path_, entries_.at(k.names[1]).line,
                "'" + k.names[1] + "' and '" + k.names[0] + "' are the same key (line " +
                    std::to_string(entries_.at(k.names[0]).line) + "); give it once");
    }
    const bool world_input = flag(key_named("worldInputMode"));
    std::string missing;
    for (const auto& k : ini_keys())
      if (k.required && !(world_input && k.world_input_drops) && !has(k))
        missing += (missing.empty() ? "" : ", ") + k.names[0];
    if (!missing.empty())
      fail_at(path_, 0,
              "missing key" + std::string(missing.find(',') == std::string::npos ? " " : "s ") + missing +
                  " (a C3VD config.ini needs width, height, cx, cy, a0..a4, c, d, e, A_cal, B_cal, X, modelTransform "
                  "and poseStartTime; with worldInputMode = 1, as C3VDv3's, not A_cal, B_cal, X or modelTransform)");
  }

  std::string path_;
  std::map<std::string, C3vdIniEntry> entries_;
};

std::string list_text(const std::vector<double>& values) { return "[" + number_list_text(values) + "]"; }

// The rgb/ frames are named 0000.png (README) or 0.png (the authors' align program reads to_string(frame)).
std::string frame_pattern(const std::string& folder, const std::string& sub) {
  const std::string dir = join_path(folder, sub);
  if (path_exists(join_path(dir, "0000.png"))) return "%04d.png";
  if (path_exists(join_path(dir, "0.png"))) return "%d.png";
  fail(dir + ": no first frame (expected " + sub + "/0000.png or " + sub + "/0.png, as in a C3VD working folder)");
}

std::string relative_to(const std::string& folder, const std::string& from, const std::string& name) {
  if (fs::equivalent(fs::absolute(folder), fs::absolute(from))) return name;
  return (fs::relative(fs::absolute(folder), fs::absolute(from)) / name).lexically_normal().string();
}

}  // namespace

std::map<std::string, C3vdIniEntry> read_c3vd_ini(const std::string& path) {
  if (!path_exists(path)) fail(path + ": no such file (a C3VD working folder has config.ini)");
  std::ifstream in(path);
  if (!in) fail(path + ": cannot read the file");
  std::map<std::string, C3vdIniEntry> out;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    line.erase(std::remove_if(line.begin(), line.end(), [](unsigned char ch) { return std::isspace(ch); }), line.end());
    if (line.empty() || line[0] == ';' || line[0] == '#') continue;
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos)
      fail_at(path, number, "expected 'key=value' (or a ';' comment), found '" + line + "'");
    const std::string key = line.substr(0, eq);
    if (key.empty()) fail_at(path, number, "a line starts with '=': the key is missing");
    auto it = out.find(key);
    if (it != out.end())
      fail_at(path, number, "'" + key + "' is given twice (also on line " + std::to_string(it->second.line) + ")");
    C3vdIniEntry entry;
    entry.line = number;
    std::stringstream fields(line.substr(eq + 1));
    std::string field;
    while (std::getline(fields, field, ',')) entry.values.push_back(field);
    if (!line.empty() && line.back() == ',') entry.values.push_back("");  // a trailing comma is an empty value
    out[key] = entry;
  }
  if (in.bad()) fail(path + ": read error");
  return out;
}

bool is_c3vd_folder(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return fs::exists(ini_path_of(path), ec);
  return fs::path(path).filename() == kIniName;
}

std::string c3vd_folder_of(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec) ? path : parent_dir(path);
}

C3vdImport import_c3vd_folder(const std::string& folder, const std::string& paths_from) {
  if (!fs::is_directory(folder)) fail(folder + ": no such folder");
  const IniReader ini(folder);
  C3vdImport out;
  auto from = [&](const std::string& config_key, const std::string& ini_key) {
    out.origins[config_key] = ini.where(key_named(ini_key));
  };

  const double a1 = ini.number(key_named("a1"));
  if (a1 != 0)
    fail_at(ini.path(), ini.line(key_named("a1")),
            "a1 = " + number_text(a1, 17) +
                ": c3reg's omnidirectional camera has no a1 term (Scaramuzza's calibration fixes it at 0)");
  for (const char* required : {"model.obj", "pose.txt"})
    if (!path_exists(join_path(folder, required)))
      fail(join_path(folder, required) + ": missing (a C3VD working folder has model.obj, pose.txt, rgb/ and depth/)");
  const std::string rgb_pattern = frame_pattern(folder, "rgb");
  // C3VDv3's keys. Its renderer's built-in frame rate is 29.97 Hz, v1's 30.
  const bool world_input = ini.flag(key_named("worldInputMode"));
  bool v3 = false;
  for (const char* key : {"worldInputMode", "disableMeshUpdates", "mask", "materialFile"}) v3 |= ini.has(key_named(key));
  const std::string mask_name = ini.has(key_named("mask")) ? ini.text(key_named("mask")) : "mask.png";
  if (path_exists(join_path(folder, "vertex_positions.bin")) && !ini.flag(key_named("disableMeshUpdates")))
    fail_at(ini.path(), ini.has(key_named("disableMeshUpdates")) ? ini.line(key_named("disableMeshUpdates")) : 0,
            join_path(folder, "vertex_positions.bin") +
                " holds a deforming mesh, which c3reg does not render yet; set disableMeshUpdates = 1 to use "
                "model.obj's vertices for every frame");
  const bool has_mask = path_exists(join_path(folder, mask_name));
  const bool has_depth = fs::is_directory(join_path(folder, "depth"));
  auto path_of = [&](const std::string& name) { return relative_to(folder, paths_from, name); };

  std::ostringstream y;
  y << "# c3reg config of the C3VD working folder " << folder << ", from " << ini.path() << "\n"
    << "# (`c3reg import c3vd` writes this; register, rendergt, sync and align read the folder the same way).\n"
    << "sequence:\n"
    << "  mesh: " << path_of("model.obj") << "\n"
    << "  rgb_folder: " << path_of("rgb") << "\n"
    << "  rgb_pattern: \"" << rgb_pattern << "\"\n"
    << "  mask: " << path_of(mask_name) << (has_mask ? "" : "  # not there yet: `c3reg mask` makes it from the frames") << "\n"
    << "  pose_log: " << path_of("pose.txt")
    << "  # time, 16 values column-major (s, mm); or 16 values, one line per frame\n";
  if (ini.has(key_named("mask"))) from("sequence.mask", "mask");
  if (ini.has(key_named("fps"))) {
    y << "  frame_rate_hz: " << number_text(ini.number(key_named("fps")), 17) << "\n";
    from("sequence.frame_rate_hz", "fps");
  } else if (v3) {
    y << "  frame_rate_hz: 29.97  # C3VDv3's code has 29.97 fps built in\n";
  } else {
    y << "  frame_rate_hz: 30  # the authors' code has 30 fps built in\n";
  }
  y << "  pose_start_time_s: " << number_text(ini.number(key_named("poseStartTime")), 17) << "  # poseStartTime\n";
  from("sequence.pose_start_time_s", "poseStartTime");
  if (world_input) {
    // The poses are the camera's in the model's frame: no hand-eye step (X, A_cal and B_cal the identity, so
    // B = A), and no model transform unless config.ini gives one.
    y << "  # worldInputMode = 1 (" << ini.where(key_named("worldInputMode"))
      << "): the pose log holds camera poses in the model's frame\n";
    for (const char* m : {"X", "A_cal", "B_cal"}) {
      y << "  " << m << ": " << list_text(matrix_row_major(Eigen::Isometry3d::Identity()));
      y << (ini.has(key_named(m)) ? "  # config.ini's is not used in world input mode" : "") << "\n";
    }
  } else {
    y << "  # config.ini's matrices are column-major; c3reg's are row-major.\n";
    for (const char* m : {"X", "A_cal", "B_cal"}) {
      y << "  " << m << ": " << list_text(ini.matrix_row_major_of(key_named(m))) << "\n";
      from(std::string("sequence.") + m, m);
    }
  }
  if (ini.has(key_named("modelTransform"))) {
    y << "  initial_transform: " << list_text(ini.numbers(key_named("modelTransform")))
      << "  # modelTransform: X-Y-Z rotations (rad, R = Rz Ry Rx), translation (mm)\n";
    from("sequence.initial_transform", "modelTransform");
  } else {
    y << "  initial_transform: [0, 0, 0, 0, 0, 0]  # no modelTransform: the mesh is in the poses' frame\n";
  }
  if (ini.has(key_named("materialFile")))
    y << "  # materialFile = " << ini.text(key_named("materialFile"))
      << " is not used: c3reg renders no textured colour yet\n";

  if (ini.has(key_named("K"))) {
    y << "keyframes:\n  K: " << ini.whole_number(key_named("K"), 1) << "\n";
    from("keyframes.K", "K");
  }
  // The measured schedule's stages (about 169, 338 and 675 px wide) for this video's width: C3VD's 1350 px gives the
  // default, 1/8, 1/4 and 1/2.
  y << "registration:\n  scales: ["
    << number_list_text(stage_scales_for_width(ini.whole_number(key_named("width"), 1))) << "]  # stage_schedule.h\n";
  if (ini.has(key_named("deltaR"))) {
    y << "  rotation_bound_rad: " << number_text(ini.number(key_named("deltaR")), 17) << "  # deltaR\n";
    from("registration.rotation_bound_rad", "deltaR");
  }
  if (ini.has(key_named("deltaT"))) {
    y << "  translation_bound_mm: " << number_text(ini.number(key_named("deltaT")), 17) << "  # deltaT\n";
    from("registration.translation_bound_mm", "deltaT");
  }

  y << "camera:\n  plugin: omni\n";
  y << "  width_px: " << ini.whole_number(key_named("width"), 1) << "\n";
  y << "  height_px: " << ini.whole_number(key_named("height"), 1) << "\n";
  from("camera.width_px", "width");
  from("camera.height_px", "height");
  for (const char* k : {"cx", "cy", "a0", "a2", "a3", "a4", "c", "d", "e"}) {
    y << "  " << k << ": " << number_text(ini.number(key_named(k)), 17) << "\n";
    from(std::string("camera.") + k, k);
  }
  y << "  stretch_convention: paper  # cuda_transposed reproduces the authors' CUDA renderer (3-4 px apart at the rim)\n";
  y << "renderer: embree\n";
  y << "depth_estimator:\n  plugin: files\n  folder: " << path_of("depth") << "\n  pattern: \"" << rgb_pattern << "\""
    << (has_depth ? "" : "  # no depth/ folder yet: the depth domain needs one") << "\n";
  y << "loss: edge_product\n";
  // No scales or optimizer: the framework's defaults are the measured schedule (stage_schedule.h; `c3reg plugins`).
  // popSize and sigma are the paper's CMA-ES population and initial step, set for every stage; the schedule keeps the
  // rest (tol_sigma).
  if (ini.has(key_named("popSize")) || ini.has(key_named("sigma"))) {
    y << "optimizer: {plugin: cmaes";
    if (ini.has(key_named("popSize"))) {
      y << ", population: " << ini.whole_number(key_named("popSize"), 4);
      from("optimizer.population", "popSize");
    }
    if (ini.has(key_named("sigma"))) {
      y << ", sigma0: " << number_text(ini.number(key_named("sigma")), 17);
      from("optimizer.sigma0", "sigma");
    }
    y << "}\n";
  }
  out.yaml = y.str();
  return out;
}

Config load_c3vd_folder(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string folder = c3vd_folder_of(path);
  const C3vdImport imported = import_c3vd_folder(folder, folder);
  Config config = Config::from_string(imported.yaml, ini_path_of(folder), folder);
  for (const auto& [key, origin] : imported.origins) config.set_origin(key, origin);
  for (const auto& o : overrides) config.apply_override(o);
  return config;
}

}  // namespace c3reg
