// The tokenizer and number parser of numeric text lines.
#include "text_fields.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace c3reg {

std::vector<std::string> split_values(const std::string& line) {
  std::vector<std::string> tokens;
  if (line.find(',') != std::string::npos) {
    std::stringstream ss(line);
    std::string token;
    while (std::getline(ss, token, ',')) {
      const auto b = token.find_first_not_of(" \t");
      const auto e = token.find_last_not_of(" \t");
      tokens.push_back(b == std::string::npos ? "" : token.substr(b, e - b + 1));
    }
    if (!line.empty() && line.back() == ',') tokens.push_back("");  // getline drops a trailing empty field
  } else {
    std::istringstream ss(line);
    std::string token;
    while (ss >> token) tokens.push_back(token);
  }
  return tokens;
}

bool parse_double(const std::string& text, double* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return errno == 0 && end == text.c_str() + text.size() && std::isfinite(*value);
}

}  // namespace c3reg
