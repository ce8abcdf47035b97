// Instructions and stack per evaluation of Eq. 10 (bmds::evaluate) over the firmware example's
// fixed states (workload.hpp), one noinline evaluate_probe() call per state between markers:
// - x86-64 (built with BMDS_PROBE_CALLGRIND): callgrind client requests, one dump per state;
// - ARM: the QEMU TCG plugin toolchains/qemu_plugin/count_between_markers.c counts the
//   instructions executed between bmds_probe_begin() and bmds_probe_end();
// - Cortex-M: also the stack high-water of one evaluation, measured by painting the stack.
// toolchains/report.sh runs it and prints the tables (numbers, not assertions).
// Output: one line per model, "<name> states=<n> stack_bytes=<max or -1>", in the order
// calibration (kCalibrationPairs empty marker pairs), chain2f, chain2, chain6f, chain6.
#include <cstdint>
#include <cstdio>

#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#include "workload.hpp"

#ifdef BMDS_PROBE_CALLGRIND
#include <valgrind/callgrind.h>
#endif

// Marker functions: the plugin keys on their first instruction. noipa (GCC): never inlined,
// never analysed as side-effect free, so neither they nor the probe calls can be dropped.
// Clang has no noipa: noinline, and the asm barriers keep the calls.
#if defined(__clang__)
#define BMDS_PROBE_OPAQUE __attribute__((noinline))
#else
#define BMDS_PROBE_OPAQUE __attribute__((noipa))
#endif
extern "C" BMDS_PROBE_OPAQUE void bmds_probe_begin() {
#ifdef BMDS_PROBE_CALLGRIND
  CALLGRIND_ZERO_STATS;
  CALLGRIND_TOGGLE_COLLECT;  // on (the run starts with --collect-atstart=no)
#endif
  __asm__ volatile("" ::: "memory");
}
extern "C" BMDS_PROBE_OPAQUE void bmds_probe_end() {
#ifdef BMDS_PROBE_CALLGRIND
  CALLGRIND_TOGGLE_COLLECT;  // off
  CALLGRIND_DUMP_STATS;
#endif
  __asm__ volatile("" ::: "memory");
}

namespace {

constexpr int kCalibrationPairs = 16;
constexpr int kTargetStatesPerModel = 1024;  // every state for d = 2, every 4th for d = 6

template <typename View>
BMDS_PROBE_OPAQUE void evaluate_probe(
    const View& model, const bmds::StateVector<typename View::Scalar, View::Dim>& xi,
    bmds::Evaluation<typename View::Scalar, View::Dim>* out) noexcept {
  *out = bmds::evaluate(model, xi);
}

#if defined(__arm__) && !defined(__linux__)
constexpr int kPaintWords = 2048;  // 8 KiB below the caller's stack pointer
constexpr std::uint32_t kPaint = 0xdeadbeefu;

/// Bytes of stack one evaluate_probe() call uses, measured: paint the stack below the current
/// stack pointer, evaluate, find the lowest overwritten word. Bare metal without interrupts:
/// nothing else writes below the stack pointer.
template <typename View>
BMDS_PROBE_OPAQUE int measure_stack_bytes(
    const View& model, const bmds::StateVector<typename View::Scalar, View::Dim>& xi) noexcept {
  std::uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  volatile std::uint32_t* low = sp - kPaintWords;
  for (int i = 0; i < kPaintWords; ++i) low[i] = kPaint;
  bmds::Evaluation<typename View::Scalar, View::Dim> out;
  evaluate_probe(model, xi, &out);
  int first = 0;
  while (first < kPaintWords && low[first] == kPaint) ++first;
  return (kPaintWords - first) * 4;
}
#endif

template <typename View>
void probe_model(const char* name, const View& model) {
  int total = 0;
  bmds_firmware::for_each_grid_state(model, [&](const auto&) { ++total; });
  const int stride = total > kTargetStatesPerModel ? total / kTargetStatesPerModel : 1;
  int index = 0;
  int states = 0;
  int stack_bytes = -1;
  double sink = 0;
  bmds_firmware::for_each_grid_state(
      model, [&](const bmds::StateVector<typename View::Scalar, View::Dim>& xi) {
        if (index++ % stride != 0) return;
        bmds::Evaluation<typename View::Scalar, View::Dim> e;
        bmds_probe_begin();
        evaluate_probe(model, xi, &e);
        bmds_probe_end();
        sink += static_cast<double>(e.velocity[0]);
        ++states;
#if defined(__arm__) && !defined(__linux__)
        const int used = measure_stack_bytes(model, xi);
        if (used > stack_bytes) stack_bytes = used;
#endif
      });
  std::printf("%s states=%d stack_bytes=%d checksum=%a\n", name, states, stack_bytes, sink);
}

}  // namespace

int main() {
  for (int i = 0; i < kCalibrationPairs; ++i) {
    bmds_probe_begin();
    bmds_probe_end();
  }
  std::printf("calibration states=%d stack_bytes=-1\n", kCalibrationPairs);
  probe_model("chain2f", chain2f::kModel);
  probe_model("chain2", chain2::kModel);
  probe_model("chain6f", chain6f::kModel);
  probe_model("chain6", chain6::kModel);
  return 0;
}
