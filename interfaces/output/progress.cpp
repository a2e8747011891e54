#include "interfaces/output/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace pinblast {

namespace {

constexpr auto kReportInterval = std::chrono::milliseconds(250);
// Reading the clock costs tens of nanoseconds; a step costs far more, but there is no reason to pay
// it every step. Read it about every 50 ms of steps, and at least every 64 steps.
constexpr double kCheckInterval_s = 0.05;
constexpr long kMaxStride = 64;

}  // namespace

ProgressReporter::ProgressReporter(double end_time, std::FILE* stream, Clock::duration quiet_for)
    : ProgressReporter(end_time, stream, quiet_for, Clock::now,
                       stream != nullptr && ::isatty(::fileno(stream)) == 1) {}

ProgressReporter::ProgressReporter(double end_time, std::FILE* stream, Clock::duration quiet_for,
                                   Now now, bool terminal)
    : end_time_(end_time),
      stream_(stream),
      enabled_(stream != nullptr && terminal),
      quiet_for_(quiet_for),
      now_(std::move(now)),
      start_(now_()) {}

ProgressReporter::~ProgressReporter() { finish(); }

void ProgressReporter::on_step(double t, long /*step*/, double /*dt*/) {
  if (!enabled_) return;
  ++steps_;
  if (--countdown_ > 0) return;
  const Clock::time_point now = now_();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? static_cast<double>(steps_) / elapsed : 0.0;
  countdown_ = rate > 0.0 ? std::clamp(static_cast<long>(std::min(rate * kCheckInterval_s, 1e6)),
                                       1L, kMaxStride)
                          : kMaxStride;
  if (now - start_ <= quiet_for_) return;
  if (shown_ && now - last_report_ < kReportInterval) return;
  report(t, now);
}

void ProgressReporter::on_frame(const Frame& frame) {
  if (frame.last) finish();
}

void ProgressReporter::report(double t, Clock::time_point now) {
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  double fraction = 1.0;
  if (end_time_ > 0.0 && std::isfinite(t)) fraction = std::clamp(t / end_time_, 0.0, 1.0);
  const double rate = elapsed > 0.0 ? static_cast<double>(steps_) / elapsed : 0.0;

  char eta[32] = "--";
  // Simulated time advances at a roughly steady rate per wall second; t > 0 is needed to know it.
  if (t > 0.0 && fraction < 1.0 && std::isfinite(t)) {
    std::snprintf(eta, sizeof eta, "%.0f s", elapsed * (end_time_ - t) / t);
  } else if (fraction >= 1.0) {
    std::snprintf(eta, sizeof eta, "0 s");
  }

  char line[128];
  const int n = std::snprintf(line, sizeof line, "%5.1f %%  %.0f steps/s  ETA %s", 100.0 * fraction,
                              rate, eta);
  const int len = std::clamp(n, 0, static_cast<int>(sizeof line) - 1);
  std::fprintf(stream_, "\r%s%*s", line, std::max(0, width_ - len), "");
  std::fflush(stream_);
  width_ = std::max(width_, len);
  shown_ = true;
  last_report_ = now;
}

void ProgressReporter::finish() {
  if (shown_) {
    std::fprintf(stream_, "\r%*s\r", width_, "");
    std::fflush(stream_);
  }
  shown_ = false;
  enabled_ = false;
}

}  // namespace pinblast
