// Counting heap allocations in tests (Eigen's test/nomalloc.cpp idea): allocation_counter.cpp
// replaces global operator new/delete and, outside ASan builds, malloc/calloc/realloc with
// counting versions. Link it into a test executable once.
#pragma once

namespace bmds::test {

/// Whether plain malloc/calloc/realloc are counted too (ASan owns malloc, so not there).
bool counts_malloc();

/// Starts counting from 0.
void start_counting_allocations();

/// Stops counting; returns the allocations since start_counting_allocations().
long stop_counting_allocations();

/// The allocations counted so far (while counting).
long counted_allocations();

/// The allocations made while body() runs.
template <typename Body>
long count_allocations(Body&& body) {
  start_counting_allocations();
  body();
  return stop_counting_allocations();
}

}  // namespace bmds::test
