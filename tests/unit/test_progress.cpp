// The progress line on simulated time: the clock is a variable the test advances and the terminal a
// plain file the reporter is told is one, so every test runs everywhere, without sleeping.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "interfaces/output/progress.hpp"

using namespace pinblast;
using namespace std::chrono_literals;

namespace {

using Clock = ProgressReporter::Clock;

// A clock that moves only when the test says a step took time.
struct SimulatedClock {
  Clock::time_point now{};
  ProgressReporter::Now reader() {
    return [this] { return now; };
  }
};

// A temporary file that stands for the terminal; text() is what was written since the last call.
class Screen {
 public:
  Screen() : file_(std::tmpfile()) {}
  ~Screen() {
    if (file_ != nullptr) std::fclose(file_);
  }
  Screen(const Screen&) = delete;
  Screen& operator=(const Screen&) = delete;

  std::FILE* file() const { return file_; }
  std::string text() {
    std::fflush(file_);
    std::fseek(file_, read_, SEEK_SET);
    std::string out;
    for (int c = std::fgetc(file_); c != EOF; c = std::fgetc(file_)) out += static_cast<char>(c);
    read_ = std::ftell(file_);
    return out;
  }

 private:
  std::FILE* file_;
  long read_ = 0;
};

// `steps` steps of `step_time` each, reaching half the end time.
void run_steps(ProgressReporter& progress, SimulatedClock& clock, int steps, double end_time,
               Clock::duration step_time) {
  for (int k = 1; k <= steps; ++k) {
    clock.now += step_time;
    progress.on_step(end_time * k / (2.0 * steps), k, 1e-3);
  }
}

}  // namespace

TEST(Progress, progress_is_quiet_off_a_terminal) {
  Screen screen;
  ASSERT_NE(screen.file(), nullptr);
  SimulatedClock clock;
  {
    ProgressReporter progress(1.0, screen.file(), 0s, clock.reader(), false);
    run_steps(progress, clock, 1000, 1.0, 10ms);  // 10 s of steps
    progress.finish();
  }
  // The default asks the stream itself; a file is not a terminal.
  {
    ProgressReporter progress(1.0, screen.file(), 0s);
    for (int k = 1; k <= 1000; ++k) progress.on_step(k * 1e-3, k, 1e-3);
  }
  const std::string shown = screen.text();
  std::printf("[progress] off a terminal: %zu characters written\n", shown.size());
  EXPECT_EQ(shown, "");
}

TEST(Progress, first_report_comes_once_the_quiet_time_is_over) {
  Screen screen;
  ASSERT_NE(screen.file(), nullptr);
  SimulatedClock clock;
  const Clock::time_point start = clock.now;
  ProgressReporter progress(10.0, screen.file(), 2s, clock.reader(), true);
  double first_report_s = -1.0;
  for (int k = 1; k <= 5000 && first_report_s < 0.0; ++k) {
    clock.now += 1ms;
    progress.on_step(k * 1e-3, k, 1e-3);
    if (!screen.text().empty())
      first_report_s = std::chrono::duration<double>(clock.now - start).count();
  }
  std::printf("[progress] quiet for 2 s: first report after %.3f s of steps\n", first_report_s);
  // The clock is read at most every 64 steps (here 50: 50 ms of steps at 1000 steps/s).
  EXPECT_GT(first_report_s, 2.0);
  EXPECT_LE(first_report_s, 2.064);
}

TEST(Progress, progress_rewrites_one_line_on_a_terminal) {
  Screen screen;
  ASSERT_NE(screen.file(), nullptr);
  SimulatedClock clock;
  ProgressReporter progress(2.0, screen.file(), 0s, clock.reader(), true);
  run_steps(progress, clock, 1000, 2.0, 1ms);  // 1 s of steps to t = 1 of 2
  const std::string shown = screen.text();
  progress.finish();
  const std::string cleared = screen.text();
  progress.on_step(1.9, 2000, 1e-3);  // nothing after finish()
  const std::string after = screen.text();

  ASSERT_FALSE(shown.empty());
  EXPECT_EQ(shown[0], '\r');
  EXPECT_EQ(shown.find('\n'), std::string::npos) << "the report must stay on one line";
  // A report at the first step, then one every 250 ms of the 1 s: 4 in all.
  long reports = 0;
  for (const char c : shown) reports += c == '\r' ? 1 : 0;
  const std::string last = shown.substr(shown.rfind('\r') + 1);
  std::printf("[progress] %ld reports in 1 s of steps, the last '%s'\n", reports, last.c_str());
  EXPECT_EQ(reports, 4);
  // At step 751: 751 steps in 0.751 s to t = 0.751 of 2, so 0.751 s * (2 - 0.751) / 0.751 = 1.2 s
  // left.
  EXPECT_EQ(last.substr(0, last.find_last_not_of(' ') + 1), " 37.5 %  1000 steps/s  ETA 1 s");
  // finish() blanks the line and leaves the cursor at its start for whatever is printed next.
  ASSERT_GE(cleared.size(), 2U);
  EXPECT_EQ(cleared.front(), '\r');
  EXPECT_EQ(cleared.back(), '\r');
  EXPECT_EQ(cleared.find_first_not_of(" \r"), std::string::npos) << cleared;
  EXPECT_EQ(after, "");
}
