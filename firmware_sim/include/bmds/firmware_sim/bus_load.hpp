// Worst-case frame durations and the bus load of the protocol (docs/can-protocol.md), with the
// bit stuffing worst case of ISO 11898-1:2015.
#pragma once

#include <string>
#include <vector>

namespace bmds::fw {

struct Bitrates {
  double nominal_bps = 1e6;  ///< arbitration phase
  double data_bps = 5e6;     ///< data phase of CAN FD frames with BRS
};

/// Bits of one frame, split by the phase they are sent in, with worst-case stuffing.
struct FrameBits {
  int nominal_bits = 0;  ///< at the nominal bitrate (incl. stuff bits there, EOF, IFS)
  int data_bits = 0;     ///< at the data bitrate (0 for classical CAN or FD without BRS)
  int stuff_bits = 0;    ///< dynamic + fixed stuff bits among the above
};

/// Classical CAN base frame with `payload_bytes` (0..8). Real-time safe: yes.
FrameBits classical_frame_bits(int payload_bytes) noexcept;

/// CAN FD base frame with `payload_bytes` (a valid FD length). With `brs`, the bits from ESI to
/// the CRC field run at the data bitrate. Real-time safe: yes.
FrameBits fd_frame_bits(int payload_bytes, bool brs) noexcept;

/// Duration of a frame [ns] at the given bitrates. Real-time safe: yes.
double frame_duration_ns(const FrameBits& bits, const Bitrates& rates) noexcept;

/// One periodic message of a bus schedule.
struct ScheduledMessage {
  std::string name;
  int payload_bytes = 0;
  bool fd = true;
  bool brs = true;
  double frames_per_s = 0.0;
};

struct LoadLine {
  ScheduledMessage message;
  FrameBits bits;
  double frame_us = 0.0;
  double busy_us_per_s = 0.0;
};

struct LoadReport {
  std::vector<LoadLine> lines;
  double load_fraction = 0.0;  ///< busy time / wall time, worst case
};

/// Worst-case load of a schedule. Real-time safe: no (allocates the report).
LoadReport compute_load(const std::vector<ScheduledMessage>& schedule, const Bitrates& rates);

/// Our protocol: SYNC + COMMAND + one FEEDBACK per joint at `cycle_hz`, heartbeats of every node
/// and the controller at `heartbeat_hz`. Real-time safe: no.
std::vector<ScheduledMessage> protocol_schedule(int joints, double cycle_hz, double heartbeat_hz);

/// The same traffic squeezed into classical CAN frames (the alternative the docs reject):
/// SYNC, two 8-byte COMMAND frames (3 joints each) and an 8-byte FEEDBACK per joint.
std::vector<ScheduledMessage> classical_schedule(int joints, double cycle_hz, double heartbeat_hz);

/// A printable table of a report. Real-time safe: no.
std::string format_load_report(const LoadReport& report, const Bitrates& rates);

}  // namespace bmds::fw
