// Declared parameters of a component, and their validated values. A component declares every key it reads
// (type, default, range or choices, unit, one line of doc); the config loader checks the YAML against that
// declaration before any data is loaded, and `c3reg plugins` prints it.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace c3reg {

enum class ParamType { Bool, Int, Double, String, Choice, DoubleList };
const char* param_type_name(ParamType type);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  std::string default_value;  // as YAML text: "100", "0.1", "true", "edge_product", "[1, 2, 3]"; "" = required
  std::string doc;            // one line
  std::string unit;           // "mm", "rad", "px", "" when unitless
  double min = -1e300, max = 1e300;  // inclusive range for Int, Double and each DoubleList element
  std::vector<std::string> choices;  // for Choice
  int list_size = -1;                // for DoubleList: required length, -1 = any

  // Builders, so declarations read as one line each.
  static ParamSpec Bool(std::string name, bool def, std::string doc);
  static ParamSpec Int(std::string name, long def, long min, long max, std::string doc);
  static ParamSpec Double(std::string name, double def, double min, double max, std::string unit, std::string doc);
  static ParamSpec String(std::string name, std::string def, std::string doc);
  static ParamSpec Choice(std::string name, std::string def, std::vector<std::string> choices, std::string doc);
  static ParamSpec DoubleList(std::string name, std::string def, int size, std::string unit, std::string doc);

  std::string range_text() const;  // "[0, 1]", "one of {a, b}", "a list of 3 numbers"
};

// Validated values (defaults filled in). Values are kept as canonical text so the resolved config can be written
// back exactly; the typed getters cannot fail for a declared name, and throw Error (a bug) for an undeclared one.
class Params {
 public:
  Params() = default;
  void set(const std::string& name, std::string canonical_value);
  bool has(const std::string& name) const;
  bool get_bool(const std::string& name) const;
  long get_int(const std::string& name) const;
  double get_double(const std::string& name) const;
  const std::string& get_string(const std::string& name) const;
  std::vector<double> get_doubles(const std::string& name) const;
  const std::map<std::string, std::string>& values() const { return values_; }

 private:
  const std::string& raw(const std::string& name) const;
  std::map<std::string, std::string> values_;
};

// Parses text as the spec's type and checks its range; on failure returns false and says why in *why.
bool parse_param_value(const ParamSpec& spec, const std::string& text, std::string* canonical, std::string* why);

// Levenshtein-nearest of candidates to word ("" when nothing is close enough to suggest).
std::string nearest_name(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace c3reg
