// bmds_can_busload: prints the worst-case bus load of the protocol (with bit stuffing) for a
// number of joints and a cycle rate, next to the classical-CAN alternative.
#include <cstdio>
#include <optional>

#include "bmds/firmware_sim/bus_load.hpp"
#include "tool_cli.hpp"

using namespace bmds::fw;

int main(int argc, char** argv) {
  CLI::App app{
      "Worst-case bus load of the bmds CAN FD protocol, and of the same traffic on "
      "classical CAN. Exit 0 when the load stays below 70 %, 1 otherwise."};
  int joints = 6;
  double rate = 1000, heartbeat = 10, nominal_bps = 1e6, data_bps = 5e6;
  app.add_option("--joints", joints, "Joint nodes on the bus")
      ->check(CLI::Range(1, 6))
      ->capture_default_str();
  app.add_option("--rate-hz", rate, "Control cycle rate")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--nominal-bps", nominal_bps, "Arbitration bit rate")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--data-bps", data_bps, "CAN FD data bit rate")
      ->check(cli::finite())
      ->capture_default_str();
  app.add_option("--heartbeat-hz", heartbeat, "Heartbeat rate of every node")
      ->check(cli::finite())
      ->capture_default_str();
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  const Bitrates rates{nominal_bps, data_bps};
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
