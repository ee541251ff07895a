/// @file
/// Counting the heap allocations of a piece of code, for tests of the "allocates nothing" contracts (the 200 Hz loop,
/// the search's inner checks). A test binary replaces the global operator new once, in one of its files, with
/// REPLAN_COUNT_ALLOCATIONS_IN_THIS_BINARY(); countAllocations(f) then returns how many f made. Test code only: a
/// library or node must not expand the macro.
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

namespace replan {

inline std::atomic<bool> counting_allocations{false};
inline std::atomic<long> allocations_counted{0};

/// The operator new calls made by `f()` on any thread while it runs.
template <class F>
long countAllocations(F&& f) {
  allocations_counted = 0;
  counting_allocations = true;
  f();
  counting_allocations = false;
  return allocations_counted.load();
}

}  // namespace replan

/// Replaces the global operator new and delete of the test binary with counting ones. Once per binary, at file scope.
/// (GCC's -Wmismatched-new-delete takes the free() of a pointer this operator new returned for a mismatch where the
/// replaced operator delete inlines; the pair is malloc and free on both sides.)
#define REPLAN_COUNT_ALLOCATIONS_IN_THIS_BINARY()                                              \
  _Pragma("GCC diagnostic ignored \"-Wmismatched-new-delete\"") void* operator new(size_t n) { \
    if (replan::counting_allocations.load(std::memory_order_relaxed))                          \
      replan::allocations_counted.fetch_add(1, std::memory_order_relaxed);                     \
    if (void* p = std::malloc(n ? n : 1)) return p;                                            \
    throw std::bad_alloc();                                                                    \
  }                                                                                            \
  void operator delete(void* p) noexcept { std::free(p); }                                     \
  void operator delete(void* p, size_t) noexcept { std::free(p); }
