#include "bmds/firmware_sim/bus_load.hpp"

#include <cstdio>

namespace bmds::fw {

namespace {

/// Worst case of dynamic stuffing: after the first 5 equal bits one stuff bit per 4 more bits
/// (a stuff bit itself starts the next run), i.e. floor((n - 1) / 4) for n stuffed bits.
int worst_dynamic_stuff(int stuffed_bits) {
  return stuffed_bits <= 0 ? 0 : (stuffed_bits - 1) / 4;
}

}  // namespace

FrameBits classical_frame_bits(int payload_bytes) noexcept {
  // SOF 1, ID 11, RTR 1, IDE 1, r0 1, DLC 4, data, CRC 15: stuffed (34 + 8n bits).
  // CRC delimiter 1, ACK 1, ACK delimiter 1, EOF 7, intermission 3: not stuffed (13 bits).
  const int stuffed = 34 + 8 * payload_bytes;
  const int stuff = worst_dynamic_stuff(stuffed);
  FrameBits bits;
  bits.nominal_bits = stuffed + stuff + 13;
  bits.stuff_bits = stuff;
  return bits;
}

FrameBits fd_frame_bits(int payload_bytes, bool brs) noexcept {
  // Arbitration phase (nominal): SOF 1, ID 11, RRS 1, IDE 1, FDF 1, res 1, BRS 1 = 17 bits.
  // Data phase (data bitrate with BRS): ESI 1, DLC 4, data 8n (dynamically stuffed together
  // with the arbitration bits), then the CRC field: stuff count 4 + CRC 17 (n <= 16) or 21,
  // with fixed stuff bits: one before the stuff count and one after every 4 bits (6 or 7).
  // Back at the nominal rate: CRC delimiter 1 (counted nominal, conservative), ACK 1,
  // ACK delimiter 1, EOF 7, intermission 3.
  const int arbitration = 17;
  const int control_and_data = 5 + 8 * payload_bytes;
  const int dynamic = worst_dynamic_stuff(arbitration + control_and_data);
  // Up to 4 of the dynamic stuff bits fall into the 17 arbitration bits; putting the maximum
  // there (where bits are slowest) bounds the duration from above.
  const int dynamic_nominal = dynamic < 4 ? dynamic : 4;
  const int dynamic_data = dynamic - dynamic_nominal;
  const int crc_bits = payload_bytes <= 16 ? 17 : 21;
  const int fixed_stuff = payload_bytes <= 16 ? 6 : 7;
  const int crc_field = 4 + crc_bits + fixed_stuff;
  const int tail = 1 + 1 + 1 + 7 + 3;
  FrameBits bits;
  bits.stuff_bits = dynamic + fixed_stuff;
  if (brs) {
    bits.nominal_bits = arbitration + dynamic_nominal + tail;
    bits.data_bits = control_and_data + dynamic_data + crc_field;
  } else {
    bits.nominal_bits = arbitration + control_and_data + dynamic + crc_field + tail;
  }
  return bits;
}

double frame_duration_ns(const FrameBits& bits, const Bitrates& rates) noexcept {
  return 1e9 * (bits.nominal_bits / rates.nominal_bps + bits.data_bits / rates.data_bps);
}

LoadReport compute_load(const std::vector<ScheduledMessage>& schedule, const Bitrates& rates) {
  LoadReport report;
  double busy_us = 0.0;
  for (const ScheduledMessage& message : schedule) {
    LoadLine line;
    line.message = message;
    line.bits = message.fd ? fd_frame_bits(message.payload_bytes, message.brs)
                           : classical_frame_bits(message.payload_bytes);
    line.frame_us = frame_duration_ns(line.bits, rates) / 1e3;
    line.busy_us_per_s = line.frame_us * message.frames_per_s;
    busy_us += line.busy_us_per_s;
    report.lines.push_back(line);
  }
  report.load_fraction = busy_us / 1e6;
  return report;
}

std::vector<ScheduledMessage> protocol_schedule(int joints, double cycle_hz, double heartbeat_hz) {
  return {
      {"SYNC", 2, true, true, cycle_hz},
      {"COMMAND", 32, true, true, cycle_hz},
      {"FEEDBACK", 12, true, true, cycle_hz * joints},
      {"HEARTBEAT", 4, true, true, heartbeat_hz * (joints + 1)},
  };
}

std::vector<ScheduledMessage> classical_schedule(int joints, double cycle_hz, double heartbeat_hz) {
  const int command_frames = (joints + 2) / 3;
  return {
      {"SYNC", 2, false, false, cycle_hz},
      {"COMMAND (3 joints)", 8, false, false, cycle_hz * command_frames},
      {"FEEDBACK", 8, false, false, cycle_hz * joints},
      {"HEARTBEAT", 4, false, false, heartbeat_hz * (joints + 1)},
  };
}

std::string format_load_report(const LoadReport& report, const Bitrates& rates) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "bitrates: nominal %.0f kbit/s, data %.0f kbit/s\n",
                rates.nominal_bps / 1e3, rates.data_bps / 1e3);
  out += line;
  std::snprintf(line, sizeof line, "%-20s %5s %4s %9s %8s %7s %9s %10s\n", "message", "bytes",
                "fmt", "frames/s", "nom.bits", "data.b", "frame.us", "busy.us/s");
  out += line;
  for (const LoadLine& l : report.lines) {
    std::snprintf(line, sizeof line, "%-20s %5d %4s %9.0f %8d %7d %9.2f %10.1f\n",
                  l.message.name.c_str(), l.message.payload_bytes,
                  l.message.fd ? (l.message.brs ? "FD+B" : "FD") : "CC", l.message.frames_per_s,
                  l.bits.nominal_bits, l.bits.data_bits, l.frame_us, l.busy_us_per_s);
    out += line;
  }
  std::snprintf(line, sizeof line, "worst-case bus load: %.1f %%\n", 100.0 * report.load_fraction);
  out += line;
  return out;
}

}  // namespace bmds::fw
