// Bus traces in candump's log format, `(sec.usec) iface ID#DATA` (CAN FD: `ID##F DATA` with the
// flags nibble, error frames: 8-digit ID with CAN_ERR_FLAG), readable by can-utils' canplayer
// and log2asc. The recorder preallocates, so recording inside the cycle does not allocate.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bmds/firmware_sim/can_frame.hpp"

namespace bmds::fw {

inline constexpr std::uint32_t kCanErrFlag = 0x20000000u;

/// Writes one candump log line (no newline) into `out` (capacity >= 160); returns its length.
/// Real-time safe: yes.
int format_candump_line(const CanFrame& frame, std::uint64_t timestamp_us, const char* iface,
                        char* out, int capacity) noexcept;

/// Parses one candump log line; false for anything malformed. Real-time safe: no.
bool parse_candump_line(const std::string& line, CanFrame& frame, std::uint64_t& timestamp_us,
                        std::string& iface);

struct TraceRecord {
  std::uint64_t timestamp_us;
  CanFrame frame;
};

class TraceRecorder {
 public:
  /// Reserves room for `capacity` frames. Real-time safe: no.
  explicit TraceRecorder(std::size_t capacity);
  /// Appends a frame; once full, counts it as lost instead. Real-time safe: yes.
  void record(const CanFrame& frame, std::uint64_t timestamp_us) noexcept;
  const std::vector<TraceRecord>& records() const { return records_; }
  std::uint64_t lost() const { return lost_; }
  /// The whole trace as candump log text. Real-time safe: no.
  std::string to_candump(const char* iface) const;

 private:
  std::vector<TraceRecord> records_;
  std::uint64_t lost_ = 0;
};

/// FNV-1a 64-bit hash (for the committed trace hash). Real-time safe: yes.
std::uint64_t fnv1a64(const std::string& text) noexcept;

}  // namespace bmds::fw
