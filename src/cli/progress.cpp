#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace iapf::cli {

namespace {

constexpr double kRedrawSeconds = 0.1;  // at most 10 updates per second

/// "1:05", "12:00:07"; "?" when unknown.
void format_duration(double s, char* buf, std::size_t size) {
  if (!std::isfinite(s) || s < 0 || s > 1e7) {
    std::snprintf(buf, size, "?");
    return;
  }
  const long t = std::lround(s);
  if (t >= 3600)
    std::snprintf(buf, size, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, size, "%ld:%02ld", t / 60, t % 60);
}

}  // namespace

Progress::Progress(bool enabled, double duration, std::FILE* out)
    : enabled_(enabled), duration_(duration), out_(out), start_(Clock::now()), last_draw_(start_) {}

bool Progress::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void Progress::redraw_if_due(double sim_time, std::size_t steps) {
  const Clock::time_point now = Clock::now();
  const double since_draw = std::chrono::duration<double>(now - last_draw_).count();
  // Aim at about 20 clock reads per redraw interval, whatever the step rate.
  const std::size_t done = steps - last_steps_;
  if (since_draw > 0 && done > 0) {
    const double per_second = static_cast<double>(done) / since_draw;
    check_every_ = std::clamp<std::size_t>(
        static_cast<std::size_t>(per_second * kRedrawSeconds / 20), 1, 1 << 16);
  }
  if (since_draw < kRedrawSeconds) return;
  last_draw_ = now;
  last_steps_ = steps;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(steps) / elapsed : 0;
  const double fraction = duration_ > 0 ? std::clamp(sim_time / duration_, 0.0, 1.0) : 0;
  const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : -1;
  char eta_text[32];
  format_duration(eta, eta_text, sizeof eta_text);
  // \r to the line start, \033[K erases what a longer previous line left.
  std::fprintf(out_, "\r  t = %.1f / %g s   %5.1f%%   %.0f steps/s   ETA %s\033[K", sim_time,
               duration_, 100 * fraction, rate, eta_text);
  std::fflush(out_);
  drawn_ = true;
}

void Progress::clear() {
  if (!enabled_ || !drawn_) return;
  std::fputs("\r\033[K", out_);
  std::fflush(out_);
  drawn_ = false;
}

}  // namespace iapf::cli
