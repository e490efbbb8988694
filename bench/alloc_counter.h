// Counts heap allocations in the benchmark binary (global operator new is replaced in
// alloc_counter.cpp), so a benchmark can assert that its loop allocates nothing.
#pragma once

#include <atomic>
#include <cstddef>

namespace shipstab::bench {
extern std::atomic<std::size_t> g_allocations;
inline std::size_t allocations() {
  return g_allocations.load(std::memory_order_relaxed);
}
}  // namespace shipstab::bench
