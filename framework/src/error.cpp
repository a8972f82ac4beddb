// Formatting of located error messages ("FILE:LINE: what was expected").
#include "c3reg/error.h"

namespace c3reg {

std::string located(const std::string& file, int line, const std::string& message) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  return where.empty() ? message : where + ": " + message;
}

void fail(const std::string& message) { throw Error(message); }

void fail_at(const std::string& file, int line, const std::string& message) {
  throw Error(located(file, line, message));
}

}  // namespace c3reg
