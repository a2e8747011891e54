// ThreadSanitizer's options for the tsan programs, built in so that a test run needs no
// environment: the first report ends the program with exit code 66, which fails the test.
// Accesses and locks inside libraries built without it (libomp's own runtime, Cyclone DDS, the C++
// runtime) are not judged: their synchronisation is invisible to it, so it would report their
// internals (libomp's team set-up, Cyclone's garbage-collector thread) as races. Archer still
// tells it of every OpenMP barrier, and pthread's calls are seen wherever they come from.
extern "C" const char* __tsan_default_options() {
  return "halt_on_error=1:exitcode=66:second_deadlock_stack=1:ignore_noninstrumented_modules=1";
}
