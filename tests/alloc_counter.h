// Heap-allocation counting for the no-allocation tests: replaces the global
// operator new/delete of the test binary. Include it from exactly ONE source
// file per test executable (the replacements are definitions).
#pragma once

#include <atomic>
#include <cstdlib>
#include <new>

// GCC 12 flags free() in the replaced operator delete as mismatched with the
// (replaced, malloc-based) operator new once both are inlined: a false positive.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace fulcrum::test::alloc {
inline std::atomic<long> count{0};
inline std::atomic<bool> counting{false};
}  // namespace fulcrum::test::alloc

void* operator new(std::size_t n) {
  if (fulcrum::test::alloc::counting.load(std::memory_order_relaxed))
    fulcrum::test::alloc::count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t al) {
  if (fulcrum::test::alloc::counting.load(std::memory_order_relaxed))
    fulcrum::test::alloc::count.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = std::aligned_alloc(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace fulcrum::test {

// Counts allocations from construction until stop().
struct AllocCounter {
  AllocCounter() {
    alloc::count = 0;
    alloc::counting = true;
  }
  long stop() {
    alloc::counting = false;
    return alloc::count.load();
  }
};

}  // namespace fulcrum::test
