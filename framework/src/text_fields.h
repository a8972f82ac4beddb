// Fields of a line of numbers (pose logs, C3VD pose files): the one tokenizer and number parser they share.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace c3reg {

// Tokens of one line: comma-separated when it has a comma (each trimmed, an empty one is kept so it is refused
// as "not a number"), otherwise whitespace-separated.
std::vector<std::string> split_values(const std::string& line);
// A whole token as a finite double; false for anything else ("", "1.5x", "nan", out of range).
bool parse_double(const std::string& text, double* value);

// Reads a text file of numbers, one record a line: blank lines and lines starting with '#' are skipped and a
// trailing '\r' is dropped; every other line must hold exactly `count` numbers, else Error "FILE:LINE: expected
// <count> values (<what>), found n" or "value k of <count> ('x') is not a number". on_line(line_number, values)
// sees each record. `file_kind` names the file in "cannot open the <file_kind>".
// `other_line(line_number, tokens)`, when given, sees each line first and returns true to take it (a record of
// another shape, such as a tracker's "missing" sample); the checks above apply to the lines it declines.
void read_number_lines(const std::string& path, const std::string& file_kind, int count, const std::string& what,
                       const std::function<void(int, const std::vector<double>&)>& on_line,
                       const std::function<bool(int, const std::vector<std::string>&)>& other_line = {});

}  // namespace c3reg
