// Work over [0, n) split into contiguous parts, one thread each (the calling thread takes the
// first part). A part's results depend on its range alone, so the caller that combines them in
// part order gets what one loop over [0, n) gives, on any number of cores.
#pragma once

#include <algorithm>
#include <thread>
#include <vector>

namespace bmds::trainer {

/// One part per thread (`threads`; 0: one per core), but none smaller than `min_items` (a
/// thread costs tens of microseconds).
inline int parts_for(long n, long min_items, int threads = 0) {
  const long wanted = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<int>(std::max(1L, std::min(wanted, n / std::max(1L, min_items))));
}

/// fn(part, begin, end) for the `parts` contiguous ranges that cover [0, n) in order.
template <typename Fn>
void for_parts(long n, int parts, Fn&& fn) {
  const auto edge = [&](int i) { return n * i / parts; };
  std::vector<std::thread> pool;
  for (int i = 1; i < parts; ++i) pool.emplace_back([&, i] { fn(i, edge(i), edge(i + 1)); });
  fn(0, edge(0), edge(1));
  for (std::thread& t : pool) t.join();
}

}  // namespace bmds::trainer
