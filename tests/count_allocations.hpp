// Counts every heap allocation of the test program that includes this header (in one of its files
// only: it replaces the global operator new). The replaced operators pair malloc with free, which
// GCC cannot see across the replacement.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// The sanitizers that own malloc (address, thread), and the one whose runtime, linked statically by
// clang, defines operator new itself (thread): GCC names them by macros, clang by __has_feature.
#if defined(__SANITIZE_THREAD__)
#define PINBLAST_SANITIZER_OWNS_NEW 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define PINBLAST_SANITIZER_OWNS_NEW 1
#endif
#endif
#if defined(PINBLAST_SANITIZER_OWNS_NEW) || defined(__SANITIZE_ADDRESS__)
#define PINBLAST_SANITIZER_OWNS_MALLOC 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PINBLAST_SANITIZER_OWNS_MALLOC 1
#endif
#endif

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
inline std::atomic<long> g_allocations{0};

// Under ThreadSanitizer nothing is counted: its build (tests/tsan) runs no allocation test.
#if !defined(PINBLAST_SANITIZER_OWNS_NEW)
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow form too (std::stable_sort's temporary buffer takes it): left to the sanitizer's
// own, its memory would come back through the free() here, a mismatch AddressSanitizer stops on.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(n ? n : 1);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
#endif
