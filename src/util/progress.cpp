#include "util/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace hibmpm {

namespace {
const char* env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}
}  // namespace

Progress::Progress(bool enabled, std::string counter)
    : enabled_(enabled),
      // mpirun hands ranks a pipe, not the terminal: HIBMPM_PROGRESS=bar asks for the bar anyway.
      tty_(enabled && (::isatty(STDERR_FILENO) || std::string_view(env_or_empty("HIBMPM_PROGRESS")) == "bar")),
      counter_(std::move(counter)),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--";
  const long long t = static_cast<long long>(std::llround(s));
  return t >= 3600 ? fmt::format("{}:{:02}:{:02}", t / 3600, (t / 60) % 60, t % 60)
                   : fmt::format("{:02}:{:02}", t / 60, t % 60);
}

void Progress::update(long long step, double time, double fraction, const std::string& detail) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double since = std::chrono::duration<double>(now - last_).count();
  fraction = std::clamp(fraction, 0.0, 1.0);
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : -1.0;
  const std::string when = counter_ == "step" ? fmt::format("  t = {:.4g} s", time) : std::string();
  if (tty_) {
    if (since < 0.1 && fraction < 1.0) return;
    constexpr int width = 30;
    const int filled = static_cast<int>(fraction * width);
    std::fprintf(stderr, "\r[%s%s] %3.0f%%  %s %lld%s  %s  ETA %s   ",
                 std::string(static_cast<size_t>(filled), '#').c_str(),
                 std::string(static_cast<size_t>(width - filled), '.').c_str(), 100 * fraction, counter_.c_str(),
                 step, when.c_str(), detail.c_str(), format_duration(eta).c_str());
    std::fflush(stderr);
  } else {
    if (since < 5.0 && step > 1) return;
    std::fprintf(stderr, "[%5.1f%%] %s %lld%s  %s  elapsed %s  ETA %s\n", 100 * fraction, counter_.c_str(), step,
                 when.c_str(), detail.c_str(), format_duration(elapsed).c_str(), format_duration(eta).c_str());
  }
  last_ = now;
}

void Progress::note(const std::string& text) {
  std::fprintf(stderr, "%shibmpm: note: %s\n", enabled_ && tty_ ? "\n" : "", text.c_str());
}

void Progress::finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace hibmpm
