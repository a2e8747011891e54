// Writing and taking samples allocates nothing in the C++ layer once the entities exist. This
// program replaces malloc and operator new by counting wrappers over glibc's own allocator, counted
// on the calling thread only (Cyclone's own threads allocate as they please), so it also prints
// what Cyclone allocates on the writing thread per sample.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <new>
#include <string>

#include "interfaces/dds/topics.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define PINBLAST_COUNT_ALLOCATIONS 0  // the sanitizer owns malloc
#else
#define PINBLAST_COUNT_ALLOCATIONS 1
#endif

namespace {

// Static TLS of the executable: reading it never allocates.
thread_local long thread_mallocs = 0;
thread_local long thread_news = 0;

}  // namespace

#if PINBLAST_COUNT_ALLOCATIONS
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) {
  ++thread_mallocs;
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  ++thread_mallocs;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  ++thread_mallocs;
  return __libc_realloc(p, n);
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) {
  ++thread_news;
  if (void* p = __libc_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
#endif

namespace {

using namespace pinblast::dds;

TEST(DdsAllocation, write_and_take_allocate_nothing_in_the_cpp_layer) {
  if (!PINBLAST_COUNT_ALLOCATIONS) GTEST_SKIP() << "malloc belongs to the sanitizer";
  DdsConfig c;
  c.domain_id = 173;
  c.partition = "pinblast_test_alloc_" + std::to_string(::getpid());
  const Participant p(c);
  const Topic<PulsePlan> topic(p);
  const Writer<PulsePlan> writer(p, topic);
  Reader<PulsePlan> reader(p, topic, 8);
  SampleBuffer<PulsePlan> in(8);
  std::uint32_t order[] = {3, 1, 2};
  PulsePlan plan{};
  plan.source_order._buffer = order;
  plan.source_order._length = plan.source_order._maximum = 3;
  const int rounds = 1000;
  std::size_t taken = 0;
  // One round first: Cyclone sets up the instance and its free lists.
  writer.write(plan);
  reader.take(in.span());
  const long news0 = thread_news, mallocs0 = thread_mallocs;
  for (int k = 0; k < rounds; ++k) {
    plan.plan_id = static_cast<std::uint64_t>(k);
    writer.write(plan);
    taken += reader.take(in.span());
  }
  const long news = thread_news - news0, mallocs = thread_mallocs - mallocs0;
  // The counters see the C++ layer and Cyclone's own calls.
  delete new int(1);
  dds_free(dds_alloc(64));
  EXPECT_EQ(thread_news - news0, news + 1);
  EXPECT_GT(thread_mallocs - mallocs0, mallocs);
  std::printf(
      "%d writes and takes (%zu taken): %ld operator new, %ld malloc/calloc/realloc "
      "(%.2f per round, on this thread, Cyclone's included)\n",
      rounds, taken, news, mallocs, static_cast<double>(mallocs) / rounds);
  EXPECT_EQ(taken, static_cast<std::size_t>(rounds));  // in-process delivery is synchronous
  EXPECT_EQ(news, 0);
}

}  // namespace
