// Progress bar drawing (see progress.h).
#include "c3reg/progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace c3reg {

Progress::Progress(std::ostream& out, int total, std::string unit, bool terminal)
    : out_(out), total_(total), unit_(std::move(unit)), terminal_(terminal), start_(std::chrono::steady_clock::now()) {}

double Progress::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double Progress::items_per_second() const {
  const double t = elapsed_s();
  return t > 0 ? done_ / t : 0;
}

void Progress::advance(int items) {
  done_ += items;
  if (terminal_) {
    draw();
    return;
  }
  const int tenth = total_ > 0 ? 10 * done_ / total_ : 10;
  if (tenth > last_tenth_) {
    last_tenth_ = tenth;
    draw();
    out_ << "\n";
  }
}

void Progress::draw() {
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
  const double rate = items_per_second();
  const double left_s = rate > 0 ? (total_ - done_) / rate : 0;
  char line[160];
  std::snprintf(line, sizeof line, "%s[%.*s%*s] %d/%d %s  %.2f %s/s  %.0f s left", terminal_ ? "\r" : "", filled,
                "==============================", kWidth - filled, "", done_, total_, unit_.c_str(), rate,
                unit_.c_str(), std::ceil(left_s));
  out_ << line << std::flush;
}

void Progress::finish() {
  if (terminal_) out_ << "\n";
  out_ << done_ << " " << unit_ << " in " << std::lround(elapsed_s() * 10) / 10.0 << " s ("
       << std::lround(items_per_second() * 100) / 100.0 << " " << unit_ << "/s)\n"
       << std::flush;
}

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

}  // namespace c3reg
