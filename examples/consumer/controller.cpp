// A controller built against an installed bmds: the generated model `arm` (bm_add_model in
// CMakeLists.txt) driven by a 1 kHz loop. Native, it prints on stdout; on a Cortex-M4F it
// prints through semihosting (picolibc), so it runs under qemu-system-arm as it is.
#include <cstdio>

#include "arm_model.hpp"  // generated at build time: namespace arm, kModel, View, State
#include "control_loop.hpp"

int main() {
  const int rejected = consumer::print_loop(arm::kModel);
  if (rejected != 0) {
    std::printf("FAILED: %d steps were rejected\n", rejected);
    return 1;
  }
  std::printf("done\n");
  return 0;
}
