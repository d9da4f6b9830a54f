#pragma once
// A live progress line on stderr: rewritten in place on a terminal, one line per update
// (throttled) in a log, so CI output stays readable.

#include <chrono>
#include <string>

namespace wheelset::cli {

class ProgressLine {
 public:
  explicit ProgressLine(std::string what);
  /// Shows `text`; `force` prints even when throttled (the last update).
  void update(const std::string& text, bool force = false);
  /// Ends the line on a terminal.
  void finish();
  double elapsedSeconds() const;

 private:
  std::string what_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace wheelset::cli
