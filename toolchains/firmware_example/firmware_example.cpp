// Firmware example: the same generated controllers on every target (x86-64, AArch64 Linux,
// Cortex-M4F, Cortex-M7, Cortex-M3), printing a fingerprint of everything they computed.
//
// For each model (tests/golden: the code generator's committed output, d = 2, K = 8 and
// d = 6, K = 15, float and double) it evaluates the field of Eq. 10 on a fixed grid and
// integrates trajectories from fixed starts, and prints an FNV-1a 64 hash over the bit patterns
// of every evaluated velocity, plus the final states in hex-float (%a, exact); then the consumer
// example's 1 kHz Stepper loop (examples/consumer) on chain2f, and for the d = 6 models the
// shipped controller cycle (controller_cycle.hpp: firmware_sim's JointController stepping the
// model through the runtime against loopback servos for 3 s), hashing every frame it sends and
// its reference after every cycle. ctest compares the whole output with the x86-64 reference
// (expected_output.txt): equal means bit-identical.
//
// On Cortex-M, output and exit code go through semihosting (picolibc's libsemihost), so the
// program runs under qemu-system-arm like any test. No heap: the ELF has no malloc (tested).
#include <cinttypes>
#include <cstdio>

#include "chain_d2_k8_double.hpp"
#include "chain_d2_k8_float.hpp"
#include "chain_d6_k15_double.hpp"
#include "chain_d6_k15_float.hpp"
#include "control_loop.hpp"
#include "controller_cycle.hpp"
#include "fp_environment.hpp"
#include "workload.hpp"

namespace {

constexpr int kTrajectorySteps = 1500;  // ~5.9 s at 2^-8 s per step: well into convergence

template <typename View>
int run_model(const char* name, const View& model) {
  using Scalar = typename View::Scalar;
  const char* scalar = sizeof(Scalar) == 4 ? "float" : "double";
  int failures = 0;
  const auto grid = bmds_firmware::evaluate_grid(model);
  std::printf("%s d=%d K=%d %s grid states=%d fnv1a64=%016" PRIx64 "\n", name, View::Dim,
              model.num_gaussians, scalar, grid.states, grid.hash);
  failures += grid.failures;
  for (int which = 0; which < 3; ++which) {
    for (int limited = 0; limited < 2; ++limited) {
      const Scalar max_speed_per_s = limited ? Scalar(0.5) : Scalar(0);
      const auto start = bmds_firmware::trajectory_start(model, which);
      const auto t =
          bmds_firmware::integrate_trajectory(model, start, kTrajectorySteps, max_speed_per_s);
      std::printf("%s trajectory %d%s steps=%d fnv1a64=%016" PRIx64 " final=", name, which,
                  limited ? " limited" : "", t.steps, t.hash);
      for (int i = 0; i < View::Dim; ++i) {
        std::printf(" %a", static_cast<double>(t.final_state[i]));  // exact: float -> double
      }
      std::printf("\n");
      failures += t.failures;
    }
  }
  return failures;
}

// The controllers live in static storage: their SYNC bookkeeping is too large for a small
// target's stack.
bmds::fw::JointController<6, chain6f::View> g_controller_float;
bmds::fw::JointController<6, chain6::View> g_controller_double;

/// The controller cycle from the start Gaussian G^K's mean, 3 s of virtual time.
template <typename View>
int run_controller_cycle(const char* name, const View& model,
                         bmds::fw::JointController<View::Dim, View>& controller) {
  constexpr int d = View::Dim;
  const int last = model.num_gaussians - 1;
  double start[d];
  for (int i = 0; i < d; ++i)
    start[i] = static_cast<double>(model.target[i] + model.mu_x[last * d + i]);
  const auto r = bmds_firmware::run_controller(model, start, 3000000, controller);
  std::printf("%s controller cycles=%" PRIu64 " commands=%" PRIu64 " frames=%" PRIu32
              " fnv1a64=%016" PRIx64 " final=",
              name, r.cycles, r.commands, r.frames, r.hash);
  for (int i = 0; i < d; ++i) std::printf(" %a", static_cast<double>(r.final_reference[i]));
  std::printf("\n");
  return r.faulted || r.commands < 2900 ? 1 : 0;
}

}  // namespace

int main() {
  if (!bmds_firmware::fp_environment_is_ieee()) {
    std::printf("FAILED: the FPU is not in IEEE mode (flush-to-zero or directed rounding)\n");
    return 1;
  }
  int failures = 0;
  failures += run_model("chain2f", chain2f::kModel);
  failures += run_model("chain2", chain2::kModel);
  failures += run_model("chain6f", chain6f::kModel);
  failures += run_model("chain6", chain6::kModel);
  // The consumer example's loop on its model (examples/consumer/arm.json is chain_d2_k8.json).
  failures += consumer::print_loop(chain2f::kModel);
  failures += run_controller_cycle("chain6f", chain6f::kModel, g_controller_float);
  failures += run_controller_cycle("chain6", chain6::kModel, g_controller_double);
  if (failures != 0) {
    std::printf(
        "FAILED: %d evaluations of finite states did not return Status::kOk, or a "
        "controller cycle faulted\n",
        failures);
    return 1;
  }
  std::printf("done\n");
  return 0;
}
