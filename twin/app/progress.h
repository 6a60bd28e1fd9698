// A progress bar on stderr for long reads, shown only on a terminal and not with --quiet.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace twin::app {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  // done/total in any unit (bytes, points); total 0 = unknown.
  void update(std::uint64_t done, std::uint64_t total);
  void finish();

  // True when stderr is a terminal.
  static bool stderrIsTerminal();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace twin::app
