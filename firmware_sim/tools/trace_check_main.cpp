// bmds_trace_check: reads a candump log (candump -L, or a virtual-bus trace) of our protocol,
// decodes every frame, and checks it: counts per message, payload checksums, COMMAND setpoints
// within the Katana-like arm's limits, and that no SYNC is missing (consecutive sequence
// numbers: the controller numbers every SYNC it sends, so a gap is a frame the trace lost).
// Exit 0 when the trace is clean and has at least --min-cycles SYNC frames, 1 otherwise, 2 for
// bad arguments or an unreadable file.
#include <cstdio>
#include <fstream>
#include <optional>
#include <string>

#include "bmds/firmware_sim/candump_log.hpp"
#include "bmds/firmware_sim/katana_arm.hpp"
#include "bmds/firmware_sim/protocol.hpp"
#include "tool_cli.hpp"

using namespace bmds::fw;

int main(int argc, char** argv) {
  CLI::App app{
      "Decodes and checks a candump log of the bmds protocol. Exit 0 when the trace is "
      "clean and has at least --min-cycles SYNC frames, 1 otherwise, 2 for bad "
      "arguments or an unreadable file."};
  std::string path;
  long min_cycles = 1, allowed_bad = 0;
  app.add_option("--log", path, "candump log (candump -L, or a virtual-bus trace)")->required();
  app.add_option("--min-cycles", min_cycles, "SYNC frames the trace must hold at least")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--expect-bad-checksums", allowed_bad,
                 "Exactly this many frames fail their payload checksum (fault-injection traces); "
                 "every other check still applies")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "bmds_trace_check: %s: cannot open\n", path.c_str());
    return 2;
  }
  std::string line;
  long line_no = 0, sync = 0, command = 0, feedback[kMaxJoints + 1] = {}, heartbeat = 0, fault = 0,
       control = 0, errors = 0, bad = 0, bad_crc = 0, unparsable = 0, beyond = 0, other = 0,
       sync_gaps = 0;
  int last_sync_seq = -1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    CanFrame f;
    std::uint64_t ts;
    std::string iface;
    if (!parse_candump_line(line, f, ts, iface)) {
      if (unparsable++ < 5)
        std::fprintf(stderr, "%s:%ld: not a candump log line: %s\n", path.c_str(), line_no,
                     line.c_str());
      continue;
    }
    if (f.error) {
      ++errors;
      continue;
    }
    int node = 0;
    DecodeStatus st = DecodeStatus::kOk;
    switch (classify(f.id, &node)) {
      case MessageKind::kSync: {
        SyncMsg m;
        st = decode(f, m);
        if (st != DecodeStatus::kOk) break;
        ++sync;
        if (last_sync_seq >= 0 && m.seq != static_cast<std::uint8_t>(last_sync_seq + 1)) {
          if (sync_gaps++ < 5)
            std::fprintf(stderr, "%s:%ld: SYNC %u follows SYNC %d\n", path.c_str(), line_no, m.seq,
                         last_sync_seq);
        }
        last_sync_seq = m.seq;
        break;
      }
      case MessageKind::kCommand: {
        CommandMsg m;
        st = decode(f, m);
        if (st == DecodeStatus::kOk) {
          ++command;
          for (int j = 0; j < katana::kJoints; ++j) {
            const double p = m.position_urad[j] * kPositionUnitRad;
            if (p < katana::kMinAngleRad[j] || p > katana::kMaxAngleRad[j]) ++beyond;
          }
        }
        break;
      }
      case MessageKind::kFeedback: {
        FeedbackMsg m;
        st = decode(f, m);
        if (st == DecodeStatus::kOk) ++feedback[node];
        break;
      }
      case MessageKind::kHeartbeat: {
        HeartbeatMsg m;
        st = decode(f, m);
        heartbeat += st == DecodeStatus::kOk;
        break;
      }
      case MessageKind::kFault: {
        FaultMsg m;
        st = decode(f, m);
        fault += st == DecodeStatus::kOk;
        break;
      }
      case MessageKind::kControl: {
        ControlMsg m;
        st = decode(f, m);
        control += st == DecodeStatus::kOk;
        break;
      }
      case MessageKind::kUnknown:
        ++other;
        break;
    }
    if (st == DecodeStatus::kBadChecksum && bad_crc < allowed_bad) {
      ++bad_crc;
      std::fprintf(stderr, "%s:%ld: bad checksum (expected): %s\n", path.c_str(), line_no,
                   line.c_str());
    } else if (st != DecodeStatus::kOk) {
      if (bad++ < 5)
        std::fprintf(stderr, "%s:%ld: %s: %s\n", path.c_str(), line_no, to_string(st),
                     line.c_str());
    }
  }
  std::printf("trace %s: %ld lines: SYNC %ld COMMAND %ld FEEDBACK", path.c_str(), line_no, sync,
              command);
  for (int n = 1; n <= kMaxJoints; ++n) std::printf(" %ld", feedback[n]);
  std::printf(" HEARTBEAT %ld FAULT %ld CONTROL %ld error-frames %ld other %ld\n", heartbeat, fault,
              control, errors, other);
  std::printf("trace %s: undecodable %ld unparsable %ld commands-beyond-limits %ld sync-gaps %ld\n",
              path.c_str(), bad, unparsable, beyond, sync_gaps);
  const bool ok = bad == 0 && unparsable == 0 && beyond == 0 && sync_gaps == 0 &&
                  bad_crc == allowed_bad && sync >= min_cycles;
  std::printf("trace %s: %s\n", path.c_str(), ok ? "OK" : "FAIL");
  return ok ? 0 : 1;
}
