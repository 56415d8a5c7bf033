// Heap-allocation counting for the no-allocation tests: replaces the global
// operator new/delete of the test binary AND interposes the C allocator
// (malloc, calloc, realloc, aligned_alloc, posix_memalign, memalign) over
// glibc's, so Eigen's dynamic buffers (std::malloc / aligned malloc) and
// allocations inside the shared libraries are counted too. Include it from
// exactly ONE source file per test executable (the replacements are
// definitions). glibc only: the interposed functions forward to __libc_*.
// Under AddressSanitizer (the sanitizer build, FULCRUM_SANITIZE) the
// sanitizer owns malloc and operator new: nothing is replaced, and the count
// comes from its allocation hook instead, which sees every malloc, calloc,
// realloc, aligned allocation and operator new of the process.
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

#if defined(__SANITIZE_ADDRESS__)
#define FULCRUM_ALLOC_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FULCRUM_ALLOC_HOOKS 1
#endif
#endif

#if defined(FULCRUM_ALLOC_HOOKS)
#include <cstddef>
// From <sanitizer/allocator_interface.h> (clang ships the header, GCC only the runtime).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                        void (*free_hook)(const volatile void*));

namespace fulcrum::test::alloc {
inline void onMalloc(const volatile void*, std::size_t) {
  if (counting.load(std::memory_order_relaxed)) count.fetch_add(1, std::memory_order_relaxed);
}
inline void onFree(const volatile void*) {}
inline const int installed = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);
}  // namespace fulcrum::test::alloc
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace fulcrum::test::alloc {
inline void note() {
  if (counting.load(std::memory_order_relaxed)) count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace fulcrum::test::alloc

extern "C" {
void* malloc(std::size_t n) noexcept {
  fulcrum::test::alloc::note();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) noexcept {
  fulcrum::test::alloc::note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) noexcept {
  fulcrum::test::alloc::note();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t al, std::size_t n) noexcept {
  fulcrum::test::alloc::note();
  return __libc_memalign(al, n);
}
void* memalign(std::size_t al, std::size_t n) noexcept {
  fulcrum::test::alloc::note();
  return __libc_memalign(al, n);
}
int posix_memalign(void** out, std::size_t al, std::size_t n) noexcept {
  fulcrum::test::alloc::note();
  void* p = __libc_memalign(al, n);
  if (!p) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void free(void* p) noexcept { __libc_free(p); }
}

// operator new counts itself and allocates with __libc_malloc (one count per new).
void* operator new(std::size_t n) {
  fulcrum::test::alloc::note();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t al) {
  fulcrum::test::alloc::note();
  const std::size_t a = static_cast<std::size_t>(al);
  if (void* p = __libc_memalign(a, (n + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
#endif  // FULCRUM_ALLOC_HOOKS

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
