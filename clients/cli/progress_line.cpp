#include "progress_line.hpp"

#include <unistd.h>

#include <cstdio>

namespace wheelset::cli {

namespace {
constexpr double kLogIntervalSeconds = 1.0;       // a log gets at most one line a second
constexpr double kTerminalIntervalSeconds = 0.1;  // a terminal is redrawn ten times a second
}  // namespace

ProgressLine::ProgressLine(std::string what)
    : what_(std::move(what)), terminal_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

double ProgressLine::elapsedSeconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::update(const std::string& text, bool force) {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (!force && printed_ && since < (terminal_ ? kTerminalIntervalSeconds : kLogIntervalSeconds)) return;
  last_ = now;
  printed_ = true;
  if (terminal_) std::fprintf(stderr, "\r\033[K%s: %s", what_.c_str(), text.c_str());
  else std::fprintf(stderr, "%s: %s\n", what_.c_str(), text.c_str());
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (terminal_ && printed_) std::fprintf(stderr, "\n");
}

}  // namespace wheelset::cli
