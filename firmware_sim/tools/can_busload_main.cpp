// bmds_can_busload: prints the worst-case bus load of the protocol (with bit stuffing) for a
// number of joints and a cycle rate, next to the classical-CAN alternative.
#include <cstdio>

#include "bmds/firmware_sim/bus_load.hpp"
#include "cli_args.hpp"

using namespace bmds::fw;

static const char kUsage[] =
    "usage: bmds_can_busload [--joints N] [--rate-hz HZ] [--nominal-bps B] [--data-bps B]\n"
    "                        [--heartbeat-hz HZ]\n";

int main(int argc, char** argv) {
  cli::Args args(argc, argv, {"joints", "rate-hz", "nominal-bps", "data-bps", "heartbeat-hz"},
                 kUsage);
  const int joints = static_cast<int>(args.number("joints", 6));
  if (joints < 1 || joints > 6) args.die("--joints must be 1..6");
  const double rate = args.number("rate-hz", 1000);
  const double heartbeat = args.number("heartbeat-hz", 10);
  const Bitrates rates{args.number("nominal-bps", 1e6), args.number("data-bps", 5e6)};
  const LoadReport fd = compute_load(protocol_schedule(joints, rate, heartbeat), rates);
  std::printf("== bmds protocol, CAN FD, %d joints at %.0f Hz ==\n%s", joints, rate,
              format_load_report(fd, rates).c_str());
  const Bitrates classic{rates.nominal_bps, rates.nominal_bps};
  const LoadReport cc = compute_load(classical_schedule(joints, rate, heartbeat), classic);
  std::printf("\n== same traffic on classical CAN (for comparison) ==\n%s",
              format_load_report(cc, classic).c_str());
  std::printf("\nverdict: %.1f %% of the bus (limit 70 %%): %s\n", 100.0 * fd.load_fraction,
              fd.load_fraction < 0.70 ? "OK" : "TOO HIGH");
  return fd.load_fraction < 0.70 ? 0 : 1;
}
