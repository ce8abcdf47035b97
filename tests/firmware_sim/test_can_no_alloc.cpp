// The cycle does not allocate: global operator new and (outside sanitizer builds) malloc are
// replaced by counting versions; thousands of simulated cycles of the whole cell (bus, six
// servos, controller, monitor, trace recorder) must leave the counters at zero, while positive
// controls inside the same counted region must trip them.
#include <atomic>
#include <catch2/catch.hpp>
#include <cstdlib>
#include <new>
#include <vector>

#include "katana_rig_fixture.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

void* operator new(std::size_t size) {
  note();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  note();
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

#if !defined(__SANITIZE_ADDRESS__)
// glibc: the executable's malloc interposes the library's; forward to the real allocator.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
#define BMDS_COUNTS_MALLOC 1
#endif

using namespace bmds::fw;
using namespace bmds::fw::test;

namespace {

template <typename Body>
long count_allocations(Body&& body) {
  g_allocations = 0;
  g_counting = true;
  body();
  g_counting = false;
  return g_allocations.load();
}

}  // namespace

TEST_CASE("thousands of cycles of the whole cell allocate nothing") {
  // Configure (allocates): the cell, faults, a push, a reserved trace.
  auto rig = make_rig(attractor(), 5, 200000);
  FaultRule drop;
  drop.action = FaultAction::kDrop;
  drop.id = kFeedbackBaseId;
  drop.mask = 0x780;
  drop.probability = 0.01;
  rig->add_fault(drop);
  rig->add_push(1, ExternalPush{1000000, 0.2, 0.0, 0});
  rig->run_until(100000);  // start-up

  const long during_cycles = count_allocations([&] { rig->run_until(3000000); });
  REQUIRE(rig->controller().stats().cycles > 2900);
  REQUIRE(rig->controller().stats().resyncs >= 1);  // the push path ran too
  REQUIRE(during_cycles == 0);

  // The fault reaction path (stop, hold, disable) does not allocate either.
  FaultRule kill;
  kill.action = FaultAction::kDrop;
  kill.id = kFeedbackBaseId + 2;
  kill.from_us = 3100000;
  rig->add_fault(kill);
  const long during_stop = count_allocations([&] { rig->run_until(4000000); });
  REQUIRE(rig->controller().state() == ControllerState::kStopped);
  REQUIRE(during_stop == 0);
}

TEST_CASE("positive controls: the counters do trip") {
  const long vector_allocations = count_allocations([] {
    std::vector<int> v;
    v.push_back(1);
    REQUIRE(v.size() == 1);
  });
  REQUIRE(vector_allocations >= 1);
#if defined(BMDS_COUNTS_MALLOC)
  const long malloc_allocations = count_allocations([] {
    void* volatile p = std::malloc(64);
    std::free(p);
  });
  REQUIRE(malloc_allocations == 1);
#endif
  // And an allocation inside a simulated cycle is seen: a trace recorder past its reserve.
  auto rig = make_rig(attractor(), 5, 0);
  rig->run_until(10000);
  TraceRecorder small(1);
  std::vector<TraceRecord> grow;
  const long in_loop = count_allocations([&] {
    rig->run_until(20000, [&](std::uint64_t t) {
      if (t % 1000 == 0) grow.push_back(TraceRecord{t, CanFrame{}});
    });
  });
  REQUIRE(in_loop >= 1);
}
