// Writing a value found by sync or align back into the user's own config file, changing nothing else in it.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

#include "c3reg/atomic_file.h"
#include "c3reg/error.h"
#include "c3reg/recording/sequence_config.h"

namespace c3reg {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) fail(path + ": cannot read the config to update it");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) lines.push_back(line);
  return lines;
}

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

std::string value_text(const std::vector<double>& value, bool list) {
  return list ? "[" + number_list_text(value) + "]" : number_text(value[0], 17);
}

int indent_of(const std::string& line) {
  return static_cast<int>(line.find_first_not_of(' ') == std::string::npos ? line.size() : line.find_first_not_of(' '));
}

// End (exclusive) of a one-line YAML value starting at `col`: a flow list to its ']', a scalar to a ' #' comment.
std::size_t value_end(const std::string& line, std::size_t col) {
  if (col < line.size() && line[col] == '[') {
    const std::size_t close = line.find(']', col);
    return close == std::string::npos ? std::string::npos : close + 1;
  }
  std::size_t end = line.find(" #", col);
  if (end == std::string::npos) end = line.size();
  while (end > col && std::isspace(static_cast<unsigned char>(line[end - 1]))) --end;
  return end;
}

// sequence.<key> in a block-style YAML config. yaml-cpp's marks give the key's and value's line and column, so
// the value's text alone is replaced; a value spread over several lines (a block list) becomes one flow list line.
std::string update_yaml(const std::string& path, const std::string& text, const std::string& key,
                        const std::string& value) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    fail_at(path, e.mark.line + 1, "YAML syntax error: " + e.msg);
  }
  std::vector<std::string> lines = split_lines(text);
  auto cannot = [&](const std::string& why) {
    fail(path + ": cannot write sequence." + key + " = " + value + " into it: " + why + "; set it by hand");
  };
  YAML::Node seq = root.IsMap() ? root["sequence"] : YAML::Node();
  if (!seq || seq.IsNull()) {
    // No sequence section (or an empty one): add it at the end, or fill the empty one.
    int seq_line = -1;
    if (root.IsMap())
      for (const auto& kv : root)
        if (kv.first.Scalar() == "sequence") seq_line = kv.first.Mark().line;
    if (seq_line >= 0) {
      lines[seq_line] = "sequence:";
      lines.insert(lines.begin() + seq_line + 1, "  " + key + ": " + value);
    } else {
      lines.push_back("sequence:");
      lines.push_back("  " + key + ": " + value);
    }
    return join_lines(lines);
  }
  if (!seq.IsMap() || seq.Style() == YAML::EmitterStyle::Flow) cannot("its 'sequence' is not a block mapping");

  int key_line = -1, next_line = -1, child_indent = -1, last_child_line = -1;
  std::size_t value_col = 0;
  int value_line = -1;
  for (auto it = seq.begin(); it != seq.end(); ++it) {
    const int line = it->first.Mark().line;
    if (child_indent < 0) child_indent = it->first.Mark().column;
    last_child_line = std::max(last_child_line, line);
    if (key_line >= 0 && next_line < 0) next_line = line;
    if (it->first.Scalar() == key) {
      key_line = line;
      value_line = it->second.Mark().line;
      value_col = static_cast<std::size_t>(it->second.Mark().column);
    }
  }
  if (key_line < 0) {
    // Not there: a new line after the section's last key (and after that key's own continuation lines).
    int insert_at = last_child_line + 1;
    while (insert_at < static_cast<int>(lines.size()) && indent_of(lines[insert_at]) > child_indent &&
           lines[insert_at].find_first_not_of(' ') != std::string::npos)
      ++insert_at;
    lines.insert(lines.begin() + insert_at, std::string(child_indent, ' ') + key + ": " + value);
    return join_lines(lines);
  }
  if (value_line == key_line && value_line >= 0) {
    std::string& line = lines[value_line];
    const std::size_t end = value_end(line, value_col);
    if (end != std::string::npos) {
      line = line.substr(0, value_col) + value + line.substr(end);
      return join_lines(lines);
    }
  }
  // A value on later lines: replace the key's lines up to the next key (keeping blank and comment lines after it).
  int stop = next_line >= 0 ? next_line : key_line + 1;
  if (next_line < 0)
    while (stop < static_cast<int>(lines.size()) && (indent_of(lines[stop]) > child_indent ||
                                                     (lines[stop].find_first_not_of(' ') != std::string::npos &&
                                                      lines[stop][indent_of(lines[stop])] == '-' &&
                                                      indent_of(lines[stop]) >= child_indent)))
      ++stop;
  while (stop - 1 > key_line) {
    const std::string& l = lines[stop - 1];
    const auto first = l.find_first_not_of(' ');
    if (first == std::string::npos || l[first] == '#') --stop;
    else break;
  }
  lines.erase(lines.begin() + key_line, lines.begin() + stop);
  lines.insert(lines.begin() + key_line, std::string(child_indent, ' ') + key + ": " + value);
  return join_lines(lines);
}

// KEY=value in config.ini: the key's line is replaced whole (the authors' parser ignores whitespace), or appended.
std::string update_ini(const std::string& text, const std::string& key, const std::string& value) {
  std::vector<std::string> lines = split_lines(text);
  for (auto& line : lines) {
    std::string compact = line;
    compact.erase(std::remove_if(compact.begin(), compact.end(), [](unsigned char c) { return std::isspace(c); }),
                  compact.end());
    if (compact.rfind(key + "=", 0) == 0) {
      line = key + "=" + value;
      return join_lines(lines);
    }
  }
  lines.push_back(key + "=" + value);
  return join_lines(lines);
}

}  // namespace

void update_sequence_config(const Config& config, SequenceValue key, const std::vector<double>& value) {
  const bool transform = key == SequenceValue::InitialTransform;
  if (value.size() != (transform ? 6u : 1u))
    fail("internal error: update_sequence_config got " + std::to_string(value.size()) + " values");
  const std::string& path = config.path();
  const std::string text = read_text(path);
  const bool ini = path.size() >= 4 && path.compare(path.size() - 4, 4, ".ini") == 0;
  std::string updated;
  if (ini) {
    // config.ini lists are bare comma-separated values.
    updated = update_ini(text, transform ? "modelTransform" : "poseStartTime", number_list_text(value, ","));
  } else {
    const std::string name = transform ? "initial_transform" : "pose_start_time_s";
    updated = update_yaml(path, text, name, value_text(value, transform));
    // The edit must read back as the value and leave every other key as it was.
    YAML::Node before = YAML::Load(text), after = YAML::Load(updated);
    YAML::Node written = after["sequence"][name];
    bool same_value = written && (transform ? written.IsSequence() && written.size() == 6 : written.IsScalar());
    for (std::size_t i = 0; same_value && i < value.size(); ++i)
      same_value = (transform ? written[i] : written).as<double>() == value[i];
    if (before["sequence"] && before["sequence"].IsMap()) before["sequence"].remove(name);
    after["sequence"].remove(name);
    if (after["sequence"].size() == 0 && !before["sequence"]) after.remove("sequence");
    if (!same_value || yaml_text(before) != yaml_text(after))
      fail(path + ": cannot write sequence." + name + " into it in place (its layout is unusual); set it by hand to " +
           value_text(value, transform));
  }
  AtomicFile file(path);
  file.write(updated);
  file.commit();
}

}  // namespace c3reg
