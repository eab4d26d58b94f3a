// The instruments of the no-allocation proofs (tests/no_alloc/no_alloc_core.cpp for the
// controller, no_alloc.cpp for the simulator): a global counting operator new (every form,
// nothrow included) and Eigen's run-time malloc check, EIGEN_RUNTIME_NO_MALLOC.
//
// Include this header FIRST, in exactly one translation unit per program: it defines the
// replacement operators new/delete (global to the program, so one definition per program), and
// EIGEN_RUNTIME_NO_MALLOC must be defined before Eigen is included, in every translation unit that
// includes Eigen. Eigen allocates with std::malloc, which the counting operator new does not see;
// its check is an eigen_assert, so the program must be built without NDEBUG (see the #error in
// each test's source).
#pragma once

#if defined(EIGEN_CORE_H) || defined(EIGEN_CORE_MODULE_H)
#error "counting_allocator.hpp must be included before Eigen: EIGEN_RUNTIME_NO_MALLOC comes too late"
#endif
#ifndef EIGEN_RUNTIME_NO_MALLOC
#define EIGEN_RUNTIME_NO_MALLOC
#endif

#include <Eigen/Core>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

namespace iapf_test {

/// Calls of any global operator new since program start.
inline std::atomic<long> g_news{0};

inline long allocation_count() noexcept { return g_news.load(); }

/// Counts the allocations of f(), with Eigen's malloc check armed around it (an Eigen heap
/// allocation inside f() fails its eigen_assert and aborts the program).
template <class F>
long allocations_during(F&& f) {
  const long before = g_news.load();
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  return g_news.load() - before;
}

/// The instruments must see an allocation, or a zero count proves nothing. Prints why not.
inline bool counter_is_live() {
  const long before = g_news.load();
  {
    std::vector<int> v(16);
    (void)v;
  }
  if (g_news.load() == before) {
    std::printf("counting operator new is not active\n");
    return false;
  }
  return true;
}

}  // namespace iapf_test

// GCC 12 warns that free() pairs with a "mismatched" new: both are ours, and both use malloc.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

void* operator new(std::size_t n) {
  ++iapf_test::g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++iapf_test::g_news;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
// The nothrow forms too (std::stable_sort's temporary buffer uses them): otherwise the library's
// own operator new would pair with our free-based delete.
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  ++iapf_test::g_news;
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  ++iapf_test::g_news;
  return std::malloc(n ? n : 1);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
