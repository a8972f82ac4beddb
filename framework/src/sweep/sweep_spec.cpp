// Reading SWEEP.yaml (with its quick profile) and expanding it into runs.
#include "c3reg/sweep/sweep_spec.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/config.h"
#include "c3reg/error.h"
#include "c3reg/params.h"

namespace c3reg {

namespace {

std::string line_of(const std::string& path, const YAML::Node& node) {
  return node.IsDefined() && node.Mark().line >= 0 ? path + ":" + std::to_string(node.Mark().line + 1) : path;
}

// Map values merge key by key; anything else replaces (a list is replaced whole, as a value).
void deep_merge(YAML::Node base, const YAML::Node& over) {
  for (const auto& kv : over) {
    const std::string key = kv.first.Scalar();
    YAML::Node child = base[key];
    if (child.IsMap() && kv.second.IsMap()) deep_merge(child, kv.second);
    else base[key] = kv.second;
  }
}

std::string yaml_value_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

void check_keys(const std::string& path, const YAML::Node& map, const std::vector<std::string>& known,
                const std::string& what) {
  for (const auto& kv : map) {
    const std::string key = kv.first.Scalar();
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string near = nearest_name(key, known), list;
    for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
    fail(line_of(path, kv.first) + ": unknown key '" + key + "' in " + what +
         (near.empty() ? "" : "; did you mean '" + near + "'?") + " (valid keys: " + list + ")");
  }
}

template <typename T>
T scalar_as(const std::string& path, const YAML::Node& node, const std::string& key, const std::string& expected) {
  try {
    if (!node.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
    return node.as<T>();
  } catch (const YAML::Exception&) {
    fail(line_of(path, node) + ": '" + key + "' must be " + expected);
  }
}

const std::vector<std::string> kSynthFields = {"count", "first_seed", "frames", "trajectory", "texture", "scale",
                                               "phantom_length_mm"};

void apply_synth_field(const std::string& where, const std::string& field, const std::string& value,
                       synth::SynthSetSettings* s) {
  auto number = [&](double lo, double hi) {
    char* end = nullptr;
    double x = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !(x >= lo && x <= hi))
      fail(where + ": synth." + field + " = '" + value + "': expected a number in [" + number_text(lo, 6) + ", " +
           number_text(hi, 6) + "]");
    return x;
  };
  auto integer = [&](double lo, double hi) {
    double x = number(lo, hi);
    if (x != static_cast<double>(static_cast<long>(x))) fail(where + ": synth." + field + " = '" + value + "': expected an integer");
    return static_cast<long>(x);
  };
  if (field == "count") s->count = static_cast<int>(integer(1, 10000));
  else if (field == "first_seed") s->first_seed = integer(0, 2147483647);
  else if (field == "frames") s->frames = static_cast<int>(integer(1, 100000));
  else if (field == "trajectory") {
    if (value != "simple" && value != "moderate" && value != "complex")
      fail(where + ": synth.trajectory = '" + value + "': expected simple, moderate or complex");
    s->trajectory = value;
  } else if (field == "texture") s->texture = value;
  else if (field == "scale") s->image_scale = number(0.05, 1);
  else if (field == "phantom_length_mm") s->phantom_length_mm = number(0, 2000);
  else {
    std::string near = nearest_name(field, kSynthFields);
    fail(where + ": unknown synthetic-set field '" + field + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"));
  }
}

// "1..10" is the integers 1 to 10; anything else is the list itself.
std::vector<YAML::Node> axis_values(const std::string& path, const std::string& name, const YAML::Node& node) {
  std::vector<YAML::Node> out;
  if (node.IsScalar()) {
    const std::string text = node.Scalar();
    const std::size_t dots = text.find("..");
    long a = 0, b = 0;
    char tail = 0;
    if (dots == std::string::npos || std::sscanf(text.c_str(), "%ld..%ld%c", &a, &b, &tail) != 2 || b < a || b - a > 10000)
      fail(line_of(path, node) + ": axis '" + name + "': expected a list of values, or a range 'A..B' of integers");
    for (long i = a; i <= b; ++i) out.push_back(YAML::Node(i));
    return out;
  }
  if (!node.IsSequence()) fail(line_of(path, node) + ": axis '" + name + "': expected a list of values");
  for (const auto& v : node) out.push_back(v);
  if (out.empty()) fail(line_of(path, node) + ": axis '" + name + "' is empty; give it at least one value");
  return out;
}

SweepAxis parse_axis(const std::string& path, const std::string& name, const YAML::Node& node) {
  SweepAxis axis;
  axis.name = name;
  axis.where = line_of(path, node);
  const bool synth_axis = name.rfind("synth.", 0) == 0;
  for (const YAML::Node& v : axis_values(path, name, node)) {
    AxisValue value;
    value.where = v.Mark().line >= 0 ? line_of(path, v) : axis.where;  // a range's values were made here
    if (v.IsMap() && v["set"]) {
      check_keys(path, v, {"label", "set"}, "a labelled value of axis '" + name + "'");
      if (!v["label"]) fail(line_of(path, v) + ": axis '" + name + "': a value with 'set:' needs a 'label:'");
      value.label = v["label"].Scalar();
      if (!v["set"].IsMap() || v["set"].size() == 0)
        fail(line_of(path, v["set"]) + ": axis '" + name + "': 'set:' must map config keys to values");
      for (const auto& kv : v["set"]) {
        const std::string key = kv.first.Scalar();
        if (key.rfind("synth.", 0) == 0) value.synth.emplace_back(key.substr(6), yaml_value_text(kv.second));
        else value.overrides.emplace_back(key, yaml_value_text(kv.second));
      }
    } else {
      if (v.IsMap() && v["label"]) fail(line_of(path, v) + ": axis '" + name + "': a value with 'label:' needs 'set:'");
      value.label = v.IsMap() && v["plugin"] ? v["plugin"].Scalar() : yaml_value_text(v);
      if (synth_axis) value.synth.emplace_back(name.substr(6), yaml_value_text(v));
      else value.overrides.emplace_back(name, yaml_value_text(v));
    }
    for (const auto& [field, text] : value.synth) {
      synth::SynthSetSettings probe;
      apply_synth_field(line_of(path, v), field, text, &probe);
    }
    for (const auto& existing : axis.values)
      if (existing.label == value.label)
        fail(line_of(path, v) + ": axis '" + name + "' has the value '" + value.label + "' twice");
    axis.values.push_back(value);
  }
  return axis;
}

}  // namespace

SweepSpec load_sweep_spec(const std::string& path, bool quick) {
  YAML::Node root = load_yaml_file(path, "sweep file");
  SweepSpec spec;
  spec.path = path;
  spec.dir = parent_dir(path);
  spec.quick = quick;
  if (!root.IsMap()) fail_at(path, 1, "expected a mapping (name:, sequences:, axes:, ...)");
  check_keys(path, root, {"name", "description", "sequences", "set", "axes", "seeds", "plots", "reference", "quick"},
             "the sweep file");
  if (quick) {
    if (!root["quick"]) fail(path + ": --quick, but the sweep file has no 'quick:' profile");
    if (!root["quick"].IsMap()) fail(line_of(path, root["quick"]) + ": 'quick' must be a mapping merged over the file");
    YAML::Node profile = YAML::Clone(root["quick"]);
    root.remove("quick");
    deep_merge(root, profile);
  } else {
    root.remove("quick");
  }
  spec.resolved = root;

  if (!root["name"]) fail(path + ": missing 'name:' (the sweep's name, used in its records)");
  spec.name = root["name"].Scalar();
  if (root["description"]) spec.description = root["description"].Scalar();

  const YAML::Node seqs = root["sequences"];
  if (!seqs) fail(path + ": missing 'sequences:' (a list of config files, or {synth: {...}})");
  if (seqs.IsSequence()) {
    if (seqs.size() == 0) fail(line_of(path, seqs) + ": 'sequences' is empty");
    for (const auto& s : seqs) spec.sequence_configs.push_back(join_path(spec.dir, s.Scalar()));
  } else if (seqs.IsMap() && seqs["synth"]) {
    check_keys(path, seqs, {"synth"}, "'sequences'");
    spec.synthetic = true;
    const YAML::Node synth = seqs["synth"];
    if (!synth.IsMap()) fail(line_of(path, synth) + ": 'sequences.synth' must be a mapping");
    check_keys(path, synth, kSynthFields, "'sequences.synth'");
    for (const auto& kv : synth)
      apply_synth_field(line_of(path, kv.second), kv.first.Scalar(), yaml_value_text(kv.second), &spec.synth);
  } else {
    fail(line_of(path, seqs) + ": 'sequences' must be a list of config files or {synth: {...}}");
  }

  if (root["set"]) {
    if (!root["set"].IsMap()) fail(line_of(path, root["set"]) + ": 'set' must map config keys to values");
    for (const auto& kv : root["set"]) {
      spec.overrides.emplace_back(kv.first.Scalar(), yaml_value_text(kv.second));
      spec.override_where[kv.first.Scalar()] = line_of(path, kv.second);
    }
  }
  if (root["axes"]) {
    if (!root["axes"].IsMap()) fail(line_of(path, root["axes"]) + ": 'axes' must map names to lists of values");
    for (const auto& kv : root["axes"]) {
      SweepAxis axis = parse_axis(path, kv.first.Scalar(), kv.second);
      if (!spec.synthetic)
        for (const auto& v : axis.values)
          if (!v.synth.empty())
            fail(axis.where + ": axis '" + axis.name + "' changes the synthetic set, but 'sequences' is a list of files");
      spec.axes.push_back(axis);
    }
  }
  spec.seeds = {1};
  if (root["seeds"]) {
    spec.seeds.clear();
    if (!root["seeds"].IsSequence() || root["seeds"].size() == 0)
      fail(line_of(path, root["seeds"]) + ": 'seeds' must be a non-empty list of integers");
    for (const auto& s : root["seeds"]) spec.seeds.push_back(scalar_as<long>(path, s, "seeds", "a list of integers"));
  }
  auto axis_named = [&](const std::string& name) {
    return std::any_of(spec.axes.begin(), spec.axes.end(), [&](const SweepAxis& a) { return a.name == name; });
  };
  if (root["plots"]) {
    if (!root["plots"].IsSequence()) fail(line_of(path, root["plots"]) + ": 'plots' must be a list");
    for (const auto& p : root["plots"]) {
      check_keys(path, p, {"type", "x", "series", "title", "log_y"}, "a plot");
      SweepPlot plot;
      plot.type = p["type"] ? p["type"].Scalar() : "";
      if (plot.type != "bar" && plot.type != "line")
        fail(line_of(path, p) + ": a plot's 'type' must be bar or line");
      plot.x = p["x"] ? p["x"].Scalar() : "";
      if (!axis_named(plot.x)) fail(line_of(path, p) + ": plot 'x: " + plot.x + "' names no axis of this sweep");
      if (p["series"]) {
        plot.series = p["series"].Scalar();
        if (!axis_named(plot.series) || plot.series == plot.x)
          fail(line_of(path, p["series"]) + ": plot 'series: " + plot.series + "' must name another axis");
      }
      plot.title = p["title"] ? p["title"].Scalar() : spec.name;
      if (p["log_y"]) plot.log_y = scalar_as<bool>(path, p["log_y"], "log_y", "true or false");
      spec.plots.push_back(plot);
    }
  }
  if (root["reference"]) {
    const YAML::Node r = root["reference"];
    check_keys(path, r, {"source", "cells"}, "'reference'");
    spec.reference.source = r["source"] ? r["source"].Scalar() : "";
    if (r["cells"]) {
      const std::vector<std::vector<std::size_t>> cells = sweep_cells(spec);
      for (const auto& kv : r["cells"]) {
        if (!kv.second.IsSequence() || kv.second.size() != 2)
          fail(line_of(path, kv.second) + ": a reference cell is [rotation_deg, translation_mm]");
        const std::string label = kv.first.Scalar();
        bool known = std::any_of(cells.begin(), cells.end(), [&](const auto& c) { return cell_label(spec, c) == label; });
        // A quick profile may drop cells; a reference to a cell no profile has is a typo.
        if (!known && !quick) fail(line_of(path, kv.first) + ": reference cell '" + label + "' is no cell of this sweep");
        spec.reference.cells.push_back({label, {scalar_as<double>(path, kv.second[0], label, "a number"),
                                                scalar_as<double>(path, kv.second[1], label, "a number")}});
      }
    }
  }
  return spec;
}

std::string file_safe(const std::string& text) {
  std::string out;
  for (char c : text) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-') ? c : '_';
  return out.empty() ? "_" : out;
}

std::vector<std::vector<std::size_t>> sweep_cells(const SweepSpec& spec) {
  std::vector<std::vector<std::size_t>> cells{{}};
  for (const auto& axis : spec.axes) {
    std::vector<std::vector<std::size_t>> next;
    for (const auto& c : cells)
      for (std::size_t i = 0; i < axis.values.size(); ++i) {
        auto d = c;
        d.push_back(i);
        next.push_back(d);
      }
    cells = next;
  }
  return cells;
}

std::string cell_label(const SweepSpec& spec, const std::vector<std::size_t>& cell) {
  std::string out;
  for (std::size_t a = 0; a < cell.size(); ++a) out += (a ? ", " : "") + spec.axes[a].values[cell[a]].label;
  return out.empty() ? "all" : out;
}

synth::SynthSetSettings cell_synth_settings(const SweepSpec& spec, const std::vector<std::size_t>& cell) {
  synth::SynthSetSettings s = spec.synth;
  for (std::size_t a = 0; a < cell.size(); ++a)
    for (const auto& [field, value] : spec.axes[a].values[cell[a]].synth) apply_synth_field(spec.axes[a].where, field, value, &s);
  return s;
}

std::vector<SweepRun> expand_sweep(
    const SweepSpec& spec, const std::function<std::vector<std::string>(const std::vector<std::size_t>&)>& sequence_configs) {
  std::vector<SweepRun> runs;
  for (const auto& cell : sweep_cells(spec)) {
    std::string folder;
    for (std::size_t a = 0; a < cell.size(); ++a)
      folder += file_safe(spec.axes[a].name) + "=" + file_safe(spec.axes[a].values[cell[a]].label) + "/";
    const std::vector<std::string> configs = sequence_configs(cell);
    for (std::size_t i = 0; i < configs.size(); ++i)
      for (long seed : spec.seeds) {
        SweepRun run;
        run.cell = cell;
        run.cell_label = cell_label(spec, cell);
        run.sequence = static_cast<int>(i);
        run.sequence_config = configs[i];
        // The sequence's folder name (seed101 for a synthetic set), else its position in the list.
        run.sequence_name = spec.synthetic ? std::filesystem::path(parent_dir(configs[i])).filename().string() : "seq" + std::to_string(i + 1);
        run.seed = seed;
        run.id = folder + file_safe(run.sequence_name) + "-seed" + std::to_string(seed);
        for (const auto& [k, v] : spec.overrides) run.overrides.push_back(k + "=" + v);
        for (std::size_t a = 0; a < cell.size(); ++a)
          for (const auto& [k, v] : spec.axes[a].values[cell[a]].overrides) run.overrides.push_back(k + "=" + v);
        run.overrides.push_back("seed=" + std::to_string(seed));
        runs.push_back(run);
      }
  }
  return runs;
}

}  // namespace c3reg
