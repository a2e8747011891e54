// Races on purpose, to show that the tsan build reports a race where it has one (the tests'
// silence would otherwise prove nothing): `rows` runs a row loop of sim/core/row_loops.hpp on two
// OpenMP threads whose rows all add to one plain counter; `threads` has two std::threads do it.
#include <cstdio>
#include <string>
#include <thread>

#include "sim/core/row_loops.hpp"

int main(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  long counter = 0;
  if (what == "rows") {
    pinblast::for_each_row(0, 9999, 2, [&](int) { ++counter; });
  } else if (what == "threads") {
    auto add = [&] {
      for (int k = 0; k < 10000; ++k) ++counter;
    };
    std::thread a(add), b(add);
    a.join();
    b.join();
  } else {
    std::fprintf(stderr, "usage: race_canary rows|threads\n");
    return 2;
  }
  std::printf("counter %ld\n", counter);
  return 0;
}
