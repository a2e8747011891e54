// A one-line progress report for interactive runs: percent of simulated time, steps per second and
// an estimate of the time left, rewritten in place with '\r'. It stays silent when the stream is
// not a terminal (logs, pipes, CI) and for runs short enough that a report would only flicker.
#pragma once

#include <chrono>
#include <cstdio>
#include <functional>

#include "sim/core/frame.hpp"

namespace pinblast {

class ProgressReporter : public RunObserver {
 public:
  using Clock = std::chrono::steady_clock;

  using Now = std::function<Clock::time_point()>;

  // The wall clock starts here, so setup before the first step counts towards `quiet_for`.
  explicit ProgressReporter(double end_time, std::FILE* stream = stderr,
                            Clock::duration quiet_for = std::chrono::seconds(2));
  // The same with the clock and the terminal given: `now` in place of Clock::now, and `terminal`
  // in place of asking whether `stream` is one (tests run on simulated time into a plain file).
  ProgressReporter(double end_time, std::FILE* stream, Clock::duration quiet_for, Now now,
                   bool terminal);
  ~ProgressReporter() override;
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  void on_step(double t, long step, double dt) override;
  void on_frame(const Frame& frame) override;  // finishes on the last frame

  // Clears the report line, if one was shown, and stops reporting. Safe to call more than once.
  void finish();

 private:
  void report(double t, Clock::time_point now);

  double end_time_;
  std::FILE* stream_;
  bool enabled_;
  Clock::duration quiet_for_;
  Now now_;
  Clock::time_point start_;
  Clock::time_point last_report_{};
  bool shown_ = false;
  int width_ = 0;       // characters of the line on screen, to blank out a longer previous one
  long steps_ = 0;      // steps seen by this reporter (the run may not start at step 0)
  long countdown_ = 1;  // steps until the clock is read again
};

}  // namespace pinblast
