#include "alloc_counter.h"

#include <cstdlib>
#include <new>

namespace {
thread_local std::int64_t g_allocations = 0;
}  // namespace

#if !defined(__SANITIZE_ADDRESS__)
#define HYBRIDGAIT_COUNT_ALLOCATIONS 1
// Replacement global allocation functions: count, then defer to malloc.
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace hybridgait::testing {

AllocationCounter::AllocationCounter() : start_(g_allocations) {}
AllocationCounter::~AllocationCounter() = default;
std::int64_t AllocationCounter::count() const { return g_allocations - start_; }
void AllocationCounter::Reset() { start_ = g_allocations; }
bool AllocationCounter::Available() {
#if defined(HYBRIDGAIT_COUNT_ALLOCATIONS)
  return true;
#else
  return false;
#endif
}

}  // namespace hybridgait::testing
