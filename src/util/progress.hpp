#pragma once
// Run progress on rank 0: a redrawn bar on a terminal, a plain line every few
// seconds otherwise (CI logs, pipes), nothing with --quiet.
#include <chrono>
#include <string>

namespace hibmpm {

class Progress {
 public:
  /// `counter` names what update() counts ("step", or "iteration" for steady
  /// runs, which then show no simulated time).
  Progress(bool enabled, std::string counter);
  /// `fraction` in [0,1]; `detail` is appended (residual, iterations).
  void update(long long step, double time, double fraction, const std::string& detail);
  void finish();
  /// A line on stderr of the rank that calls it ("hibmpm: note: ..."), below the bar if one is
  /// drawn; printed with --quiet too.
  void note(const std::string& text);

 private:
  bool enabled_, tty_;
  std::string counter_;
  std::chrono::steady_clock::time_point start_, last_;
};

std::string format_duration(double seconds);

}  // namespace hibmpm
