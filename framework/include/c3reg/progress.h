// A progress bar for long jobs: items done, items per second and time left. On a terminal it redraws one line;
// into a file or pipe it writes a plain line at every tenth of the work, so logs stay readable.
#pragma once

#include <chrono>
#include <ostream>
#include <string>

namespace c3reg {

class Progress {
 public:
  // total: items this run will do (items skipped, e.g. already written, are not counted).
  Progress(std::ostream& out, int total, std::string unit, bool terminal);
  void advance(int items = 1);
  void finish();  // ends the line; prints the final rate
  double items_per_second() const;
  double elapsed_s() const;

 private:
  void draw();
  std::ostream& out_;
  int total_, done_ = 0, last_tenth_ = 0;
  std::string unit_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_;
};

// True when the standard error stream is a terminal.
bool stderr_is_terminal();

}  // namespace c3reg
