// A replacement operator new that counts, preloaded into python3 by tests/python/test_allocation.py
// (LD_PRELOAD), as tests/sim/step_allocation_test.cpp counts the step loop's allocations in C++.
#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<long> g_blocks{0};
std::atomic<bool> g_counting{false};
}  // namespace

extern "C" void fuselab_count_new(int on) {
  if (on) g_blocks = 0;
  g_counting = on != 0;
}
extern "C" long fuselab_new_blocks() { return g_blocks.load(); }

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_blocks.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return operator new(n);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
