// Fields of a line of numbers (pose logs, C3VD pose files): the one tokenizer and number parser they share.
#pragma once

#include <string>
#include <vector>

namespace c3reg {

// Tokens of one line: comma-separated when it has a comma (each trimmed, an empty one is kept so it is refused
// as "not a number"), otherwise whitespace-separated.
std::vector<std::string> split_values(const std::string& line);
// A whole token as a finite double; false for anything else ("", "1.5x", "nan", out of range).
bool parse_double(const std::string& text, double* value);

}  // namespace c3reg
