#include "bmds/firmware_sim/candump_log.hpp"

#include <cstdio>
#include <cstdlib>

namespace bmds::fw {

namespace {

const char kHex[] = "0123456789ABCDEF";

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

int format_candump_line(const CanFrame& frame, std::uint64_t timestamp_us, const char* iface,
                        char* out, int capacity) noexcept {
  const unsigned long long seconds = timestamp_us / 1000000u;
  const unsigned long long micros = timestamp_us % 1000000u;
  int n;
  if (frame.error) {
    n = std::snprintf(out, static_cast<std::size_t>(capacity), "(%010llu.%06llu) %s %08X#", seconds,
                      micros, iface, kCanErrFlag | frame.id);
  } else if (frame.fd) {
    const unsigned flags = frame.brs ? 1u : 0u;
    n = std::snprintf(out, static_cast<std::size_t>(capacity), "(%010llu.%06llu) %s %03X##%X",
                      seconds, micros, iface, frame.id, flags);
  } else {
    n = std::snprintf(out, static_cast<std::size_t>(capacity), "(%010llu.%06llu) %s %03X#", seconds,
                      micros, iface, frame.id);
  }
  if (n < 0 || n + 2 * frame.len + 1 > capacity) return 0;
  for (int i = 0; i < frame.len; ++i) {
    out[n++] = kHex[frame.data[i] >> 4];
    out[n++] = kHex[frame.data[i] & 0xF];
  }
  out[n] = '\0';
  return n;
}

bool parse_candump_line(const std::string& line, CanFrame& frame, std::uint64_t& timestamp_us,
                        std::string& iface) {
  // (sssssssss.uuuuuu) iface ID#DATA
  if (line.size() < 4 || line[0] != '(') return false;
  const std::size_t close = line.find(')');
  const std::size_t dot = line.find('.');
  if (close == std::string::npos || dot == std::string::npos || dot > close) return false;
  if (close - dot - 1 != 6) return false;
  std::uint64_t seconds = 0, micros = 0;
  for (std::size_t i = 1; i < dot; ++i) {
    if (line[i] < '0' || line[i] > '9') return false;
    seconds = seconds * 10 + static_cast<std::uint64_t>(line[i] - '0');
  }
  for (std::size_t i = dot + 1; i < close; ++i) {
    if (line[i] < '0' || line[i] > '9') return false;
    micros = micros * 10 + static_cast<std::uint64_t>(line[i] - '0');
  }
  if (close + 1 >= line.size() || line[close + 1] != ' ') return false;
  const std::size_t space = line.find(' ', close + 2);
  if (space == std::string::npos || space == close + 2) return false;
  iface = line.substr(close + 2, space - close - 2);
  const std::size_t hash = line.find('#', space + 1);
  if (hash == std::string::npos) return false;
  const std::string id_text = line.substr(space + 1, hash - space - 1);
  if (id_text.size() != 3 && id_text.size() != 8) return false;
  std::uint32_t id = 0;
  for (char c : id_text) {
    const int v = hex_value(c);
    if (v < 0) return false;
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  frame = CanFrame{};
  std::size_t pos = hash + 1;
  if (id_text.size() == 8) {
    if ((id & kCanErrFlag) == 0) return false;  // we only use base frames and error frames
    frame.error = true;
    frame.fd = false;
    frame.brs = false;
    frame.id = id & ~kCanErrFlag;
  } else {
    if (id > 0x7FF) return false;
    frame.id = id;
    if (pos < line.size() && line[pos] == '#') {
      if (pos + 1 >= line.size()) return false;
      const int flags = hex_value(line[pos + 1]);
      if (flags < 0 || flags > 7) return false;  // BRS 1, ESI 2, FDF 4 (newer can-utils)
      frame.fd = true;
      frame.brs = (flags & 1) != 0;
      pos += 2;
    } else {
      frame.fd = false;
      frame.brs = false;
    }
  }
  const std::size_t hex_chars = line.size() - pos;
  if (hex_chars % 2 != 0) return false;
  const std::size_t len = hex_chars / 2;
  if (len > static_cast<std::size_t>(frame.fd ? 64 : 8)) return false;
  if (frame.fd && !is_valid_fd_length(static_cast<int>(len))) return false;
  for (std::size_t i = 0; i < len; ++i) {
    const int hi = hex_value(line[pos + 2 * i]);
    const int lo = hex_value(line[pos + 2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    frame.data[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  frame.len = static_cast<std::uint8_t>(len);
  timestamp_us = seconds * 1000000u + micros;
  return true;
}

TraceRecorder::TraceRecorder(std::size_t capacity) {
  records_.reserve(capacity);
}

void TraceRecorder::record(const CanFrame& frame, std::uint64_t timestamp_us) noexcept {
  if (records_.size() == records_.capacity()) {
    ++lost_;
    return;
  }
  records_.push_back(TraceRecord{timestamp_us, frame});
}

std::string TraceRecorder::to_candump(const char* iface) const {
  std::string text;
  text.reserve(records_.size() * 64);
  char line[192];
  for (const TraceRecord& r : records_) {
    if (format_candump_line(r.frame, r.timestamp_us, iface, line, sizeof line) > 0) {
      text += line;
      text += '\n';
    }
  }
  return text;
}

std::uint64_t fnv1a64(const std::string& text) noexcept {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ull;
  }
  return hash;
}

}  // namespace bmds::fw
