// Config loading, --set overrides and validation against declared parameters.
#include "c3reg/config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/plugin.h"

namespace c3reg {

namespace {

std::vector<std::string> split_dots(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

std::string scalar_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

// yaml-cpp keeps both entries of a key given twice and answers the first: a second `seed:` would be silently
// ignored. Error naming both lines.
void refuse_duplicate_keys(const YAML::Node& node, const std::string& file) {
  if (node.IsSequence())
    for (const auto& element : node) refuse_duplicate_keys(element, file);
  if (!node.IsMap()) return;
  std::map<std::string, int> first_line;
  for (const auto& kv : node) {
    if (kv.first.IsScalar()) {
      const int line = kv.first.Mark().line + 1;
      const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), line);
      if (!fresh)
        fail_at(file, line, "key '" + kv.first.Scalar() + "' is given twice (lines " + std::to_string(it->second) +
                                " and " + std::to_string(line) + "); keep one");
    }
    refuse_duplicate_keys(kv.second, file);
  }
}

}  // namespace

Config Config::load(const std::string& path, const std::vector<std::string>& overrides) {
  if (!path_exists(path)) fail(path + ": no such config file");
  std::ifstream in(path);
  if (!in) fail(path + ": cannot read config file");
  std::stringstream text;
  text << in.rdbuf();
  Config config = from_string(text.str(), path);
  // Every key has a default, so an empty file would run on them and fail far from the cause (on pose times).
  if (config.root_.size() == 0)
    fail_at(path, 1, "the config file holds no settings; a sequence config needs at least a sequence: section "
                     "(see configs/templates/register.yaml)");
  config.dir_ = parent_dir(path);
  for (const auto& o : overrides) config.apply_override(o);
  return config;
}

Config Config::from_string(const std::string& yaml, const std::string& name, const std::string& dir) {
  Config config;
  config.path_ = name;
  config.dir_ = dir;
  try {
    config.root_ = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    fail_at(name, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  refuse_duplicate_keys(config.root_, name);
  if (config.root_.IsNull()) config.root_ = YAML::Node(YAML::NodeType::Map);
  if (!config.root_.IsMap()) fail_at(name, 1, "expected a mapping of sections (camera:, loss:, ...) at the top level");
  return config;
}

void Config::apply_override(const std::string& assignment) {
  std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    fail("--set " + assignment + ": expected KEY=VALUE, e.g. --set optimizer.population=50");
  std::string key = assignment.substr(0, eq), value = assignment.substr(eq + 1);
  std::vector<std::string> parts = split_dots(key);
  YAML::Node value_node;
  try {
    value_node = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    // A list or mapping that does not parse is a mistake, not a name: `optimizer=[{plugin: cmaes` must not read as
    // an optimizer of that name.
    const std::size_t first = value.find_first_not_of(" \t");
    if (first != std::string::npos && std::string("[{\"'").find(value[first]) != std::string::npos)
      fail("--set " + assignment + ": YAML syntax error in the value: " + e.msg);
    value_node = YAML::Node(value);
  }
  // A value that YAML reads as no document at all ("%04d.png" starts like a directive) is the text itself.
  if (value_node.IsNull() && value.find_first_not_of(" \t") != std::string::npos && value != "null" && value != "~")
    value_node = YAML::Node(value);
  // A key that names no stage inside a list of stages sets it in every stage: --set optimizer.population=50 works
  // whether the config gives one optimizer or one per scale.
  auto in_every_stage = [&](std::size_t i, std::size_t n_stages) {
    auto joined = [&](std::size_t from, std::size_t to) {
      std::string out;
      for (std::size_t k = from; k < to; ++k) out += (out.empty() ? "" : ".") + parts[k];
      return out;
    };
    for (std::size_t stage = 1; stage <= n_stages; ++stage) {
      const std::string stage_key = joined(0, i) + "." + std::to_string(stage) + "." + joined(i, parts.size());
      apply_override(stage_key + "=" + value);
      override_origin_[stage_key] = "--set " + assignment;
    }
    override_origin_[key] = "--set " + assignment;
  };
  auto names_a_stage = [](const std::string& part) {
    return !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
  };
  // yaml-cpp nodes are handles: walk with a copy of each child so assignment rebinds into the tree.
  std::vector<YAML::Node> chain{root_};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node parent = chain.back();
    if (parent.IsSequence() && !names_a_stage(parts[i])) return in_every_stage(i, parent.size());
    if (parent.IsSequence()) {
      // A list of stages is addressed 1-based, as errors name it: --set optimizer.2.population=24.
      char* end = nullptr;
      long index = std::strtol(parts[i].c_str(), &end, 10);
      if (*end != '\0' || index < 1 || index > static_cast<long>(parent.size()))
        fail("--set " + assignment + ": '" + parts[i] + "' is not a stage number from 1 to " + std::to_string(parent.size()));
      YAML::Node element = parent[static_cast<std::size_t>(index - 1)];
      if (element.IsScalar()) {
        YAML::Node promoted(YAML::NodeType::Map);
        promoted["plugin"] = element.Scalar();
        parent[static_cast<std::size_t>(index - 1)] = promoted;
        element = parent[static_cast<std::size_t>(index - 1)];
      }
      chain.push_back(element);
      continue;
    }
    YAML::Node child = parent[parts[i]];
    if (child.IsScalar()) {
      // `loss: edge_ncc` then `--set loss.sigma=2`: promote the name to {plugin: name}.
      YAML::Node promoted(YAML::NodeType::Map);
      promoted["plugin"] = child.Scalar();
      parent[parts[i]] = promoted;
      child = parent[parts[i]];
    } else if (!child.IsDefined() || child.IsNull()) {
      parent[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = parent[parts[i]];
    }
    chain.push_back(child);
  }
  YAML::Node parent = chain.back();
  if (parent.IsSequence() && !names_a_stage(parts.back())) return in_every_stage(parts.size() - 1, parent.size());
  if (!parent.IsMap() && !parent.IsNull()) fail("--set " + assignment + ": '" + key + "' is not inside a mapping");
  parent[parts.back()] = value_node;
  override_origin_[key] = "--set " + assignment;
}

std::string Config::where(const std::string& key_path, const YAML::Node& node) const {
  // An override of a section also set everything in it: `--set loss=edge_ncc` is where loss.plugin came from.
  for (std::string path = key_path;;) {
    auto it = override_origin_.find(path);
    if (it != override_origin_.end()) return it->second;
    const std::size_t dot = path.rfind('.');
    if (dot == std::string::npos) break;
    path.erase(dot);
  }
  int line = node.IsDefined() ? node.Mark().line : -1;
  return line >= 0 ? path_ + ":" + std::to_string(line + 1) : path_;
}

Params resolve_params(const Config& config, const std::string& section_path, const YAML::Node& section,
                      const std::vector<ParamSpec>& specs, const std::vector<std::string>& reserved) {
  Params params;
  if (section.IsDefined() && !section.IsNull() && !section.IsMap())
    fail(config.where(section_path, section) + ": '" + section_path + "' must be a mapping of parameters");
  std::vector<std::string> valid;
  for (const auto& s : specs) valid.push_back(s.name);
  if (section.IsMap()) {
    for (const auto& kv : section) {
      const std::string key = kv.first.Scalar();
      if (std::find(reserved.begin(), reserved.end(), key) != reserved.end()) continue;
      const std::string full = section_path.empty() ? key : section_path + "." + key;
      auto spec = std::find_if(specs.begin(), specs.end(), [&](const ParamSpec& s) { return s.name == key; });
      if (spec == specs.end()) {
        std::string near = nearest_name(key, valid);
        std::string msg = config.where(full, kv.first) + ": unknown key '" + key + "' in '" + section_path + "'";
        msg += near.empty() ? "" : "; did you mean '" + near + "'?";
        std::string list;
        for (const auto& v : valid) list += (list.empty() ? "" : ", ") + v;
        msg += " (valid keys: " + (list.empty() ? std::string("none") : list) + ")";
        fail(msg);
      }
      std::string canonical, why;
      if (!kv.second.IsScalar() && spec->type != ParamType::DoubleList)
        fail(config.where(full, kv.second) + ": '" + full + "' must be a single " + param_type_name(spec->type) +
             " in " + spec->range_text());
      if (!parse_param_value(*spec, scalar_text(kv.second), &canonical, &why))
        fail(config.where(full, kv.second) + ": '" + full + "': " + why);
      params.set(key, canonical);
    }
  }
  for (const auto& spec : specs) {
    if (params.has(spec.name)) continue;
    if (spec.default_value.empty() && spec.type != ParamType::String)
      fail(config.where(section_path, section) + ": '" + section_path + "." + spec.name + "' is required (" +
           spec.doc + ")");
    std::string canonical, why;
    if (!parse_param_value(spec, spec.default_value, &canonical, &why))
      fail("internal error: default of '" + section_path + "." + spec.name + "' is invalid: " + why);
    params.set(spec.name, canonical);
  }
  return params;
}

std::string component_name(const Config& config, const std::string& section_path, const YAML::Node& node,
                           const std::string& fallback) {
  if (!node.IsDefined() || node.IsNull()) {
    if (fallback.empty()) fail(config.path() + ": section '" + section_path + "' is required (its plugin: name)");
    return fallback;
  }
  if (node.IsScalar()) return node.Scalar();
  if (node.IsMap()) {
    if (node["plugin"] && node["plugin"].IsScalar()) return node["plugin"].Scalar();
    if (!fallback.empty()) return fallback;
    fail(config.where(section_path, node) + ": section '" + section_path + "' needs 'plugin: NAME'");
  }
  fail(config.where(section_path, node) + ": section '" + section_path + "' must be a plugin name or a mapping");
}

Params resolve_component(const Config& config, const Registry& registry, ComponentKind kind,
                         const std::string& section_path, const YAML::Node& node, const std::string& fallback,
                         std::string* name) {
  *name = component_name(config, section_path, node, fallback);
  const ComponentInfo* info = registry.find(kind, *name);
  if (!info) {
    try {
      registry.require(kind, *name);
    } catch (const Error& e) {
      YAML::Node at = node.IsMap() && node["plugin"] ? node["plugin"] : node;
      fail(config.where(section_path + ".plugin", at) + ": '" + section_path + "': " + e.what());
    }
  }
  // `--set depth_estimator.plugin=onnx` on a config written for `files`: the file's keys that the new plugin does not
  // have (its `folder`) belonged to the old one, so they are dropped rather than refused. Keys set on the command
  // line, and keys the new plugin shares (a camera's width_px, from omni to pinhole), stay.
  YAML::Node section = node.IsMap() ? node : YAML::Node();
  auto set_on_command_line = [&](const std::string& key_path) {
    return config.where(key_path, YAML::Node()).rfind("--set ", 0) == 0;
  };
  if (section.IsMap() && set_on_command_line(section_path + ".plugin")) {
    YAML::Node kept(YAML::NodeType::Map);
    for (const auto& kv : section) {
      const std::string key = kv.first.Scalar();
      const bool known = key == "plugin" || std::any_of(info->params.begin(), info->params.end(),
                                                        [&](const ParamSpec& s) { return s.name == key; });
      if (known || set_on_command_line(section_path + "." + key)) kept[kv.first] = kv.second;
    }
    section = kept;
  }
  return resolve_params(config, section_path, section, info->params, {"plugin"});
}

YAML::Node params_to_yaml(const Params& params, const std::vector<ParamSpec>& specs) {
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& spec : specs) {
    const std::string& text = params.get_string(spec.name);
    if (spec.type == ParamType::DoubleList) {
      out[spec.name] = YAML::Load(text);
    } else {
      out[spec.name] = text;
    }
  }
  return out;
}

namespace {

// A YAML file must be UTF-8, but a path may hold any bytes: each byte that is not part of a valid UTF-8 sequence
// becomes the four characters \xNN, so the file stays readable by every YAML reader and the byte is still there.
std::string utf8_text(const std::string& text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    const int length = c < 0x80 ? 1 : (c >> 5) == 0x6 && c >= 0xC2 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E && c <= 0xF4 ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size();
    for (int k = 1; valid && k < length; ++k) valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (valid && length == 3) {  // no overlong forms, no UTF-16 surrogates
      const unsigned char c1 = static_cast<unsigned char>(text[i + 1]);
      valid = !(c == 0xE0 && c1 < 0xA0) && !(c == 0xED && c1 >= 0xA0);
    }
    if (valid && length == 4) {
      const unsigned char c1 = static_cast<unsigned char>(text[i + 1]);
      valid = !(c == 0xF0 && c1 < 0x90) && !(c == 0xF4 && c1 >= 0x90);
    }
    if (valid) {
      out.append(text, i, length);
      i += length;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", c);
      out += escaped;
      ++i;
    }
  }
  return out;
}

// yaml-cpp turns a double put into a Node into text with 17 significant digits (0.1 becomes 0.10000000000000001):
// a scalar that is exactly that text of some double becomes the shortest text of the same double. Text of another
// form ("1.10", "%04d.png", a 17-digit integer) is left as it is, so only the spelling of numbers changes.
std::string shortest_number_text(const std::string& text) {
  if (text.size() < 17 || text.find_first_not_of("0123456789+-.e") != std::string::npos) return text;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (*end != '\0' || !std::isfinite(value)) return text;
  std::ostringstream as_yaml_cpp;  // yaml-cpp's own encoding (convert<double>::encode)
  as_yaml_cpp.precision(std::numeric_limits<double>::max_digits10);
  as_yaml_cpp << value;
  return as_yaml_cpp.str() == text ? round_trip_text(value) : text;
}

// A copy for writing: UTF-8 text (utf8_text) and numbers in their shortest exact form (shortest_number_text).
YAML::Node text_copy(const YAML::Node& node) {
  if (node.IsScalar()) {
    // Always a new node: a node that is in the tree twice (a section in both a record's settings and its config)
    // would be written as a YAML anchor and alias, which readers other than yaml-cpp handle poorly.
    YAML::Node out(shortest_number_text(utf8_text(node.Scalar())));
    out.SetTag(node.Tag());
    out.SetStyle(node.Style());
    return out;
  }
  if (node.IsSequence()) {
    YAML::Node out(YAML::NodeType::Sequence);
    out.SetStyle(node.Style());
    for (const auto& element : node) out.push_back(text_copy(element));
    return out;
  }
  if (node.IsMap()) {
    YAML::Node out(YAML::NodeType::Map);
    out.SetStyle(node.Style());
    for (const auto& kv : node) out[text_copy(kv.first)] = text_copy(kv.second);
    return out;
  }
  return node.IsNull() ? YAML::Node(YAML::NodeType::Null) : node;
}

}  // namespace

YAML::Node flow_list(const std::vector<double>& values) {
  YAML::Node n(values);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

std::string yaml_text(const YAML::Node& node) {
  YAML::Emitter e;
  e << text_copy(node);
  return std::string(e.c_str()) + "\n";
}

YAML::Node load_yaml_file(const std::string& path, const std::string& what) {
  if (!path_exists(path)) fail(path + ": no such " + what);
  try {
    YAML::Node node = YAML::LoadFile(path);
    refuse_duplicate_keys(node, path);
    return node;
  } catch (const YAML::ParserException& e) {
    fail_at(path, e.mark.line + 1, "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    fail(path + ": cannot read the " + what + ": " + e.msg);
  }
}

}  // namespace c3reg
