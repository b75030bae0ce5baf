// The grid job's progress line on stderr.
#include "hybridgait/study/grid_progress.h"

#include <unistd.h>

#include <cstdio>
#include <utility>

namespace hybridgait {
namespace {

double Seconds(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

std::string Duration(double s) {
  char b[32];
  if (s < 90) {
    std::snprintf(b, sizeof b, "%.0f s", s);
  } else if (s < 5400) {
    std::snprintf(b, sizeof b, "%.0f min", s / 60);
  } else {
    std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  }
  return b;
}

}  // namespace

GridProgressLine::GridProgressLine(std::string label, bool enabled)
    : label_(std::move(label)), enabled_(enabled), tty_(::isatty(STDERR_FILENO) == 1),
      start_(Clock::now()), last_(start_) {}

GridProgressLine::~GridProgressLine() {
  if (shown_ && tty_) std::fputc('\n', stderr);
}

void GridProgressLine::Done(long done, long total) {
  if (!enabled_ || total <= 0) return;
  total_ = total;
  const Clock::time_point now = Clock::now();
  const double elapsed = Seconds(now - start_);
  const double since = Seconds(now - last_);
  if (elapsed < 1.0 || (done < total_ && since < (tty_ ? 0.2 : 5.0))) return;
  last_ = now;
  shown_ = true;
  const double rate = done / elapsed;
  const double left = rate > 0 ? (total_ - done) / rate : 0;
  char tail[160];
  std::snprintf(tail, sizeof tail, "%ld/%ld points, %.3g/s, %s left", done, total_, rate,
                Duration(left).c_str());
  if (tty_) {
    const int width = 30;
    const int full = static_cast<int>(width * done / total_);
    std::string bar(static_cast<size_t>(full), '#');
    bar += std::string(static_cast<size_t>(width - full), '-');
    std::fprintf(stderr, "\r%s [%s] %s ", label_.c_str(), bar.c_str(), tail);
  } else {
    std::fprintf(stderr, "%s: %s\n", label_.c_str(), tail);
  }
  std::fflush(stderr);
}

}  // namespace hybridgait
