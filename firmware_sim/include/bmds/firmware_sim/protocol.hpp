// The bmds joint-servo protocol over CAN FD (docs/can-protocol.md, firmware_sim/bmds_joints.dbc).
//
// Nominal bitrate 1 Mbit/s, data bitrate 5 Mbit/s (BRS), 11-bit identifiers, little-endian
// fields. Every payload starts with an 8-bit sequence counter and ends with a CRC-8/AUTOSAR over
// the identifier and the rest of the payload (crc8.hpp). One cycle (1 kHz):
//   controller: SYNC (0x080)  ->  servos sample and answer FEEDBACK (0x180 + node)
//   controller: COMMAND (0x100, all joints in one frame) before the next SYNC
// plus HEARTBEAT (0x700 + node, 10 Hz), FAULT (0x080 + node, on event) and CONTROL (0x000,
// enable / disable / fault reset, on event).
#pragma once

#include <cmath>
#include <cstdint>

#include "bmds/firmware_sim/can_frame.hpp"
#include "bmds/firmware_sim/crc8.hpp"

namespace bmds::fw {

inline constexpr int kMaxJoints = 6;  ///< joints per COMMAND frame, nodes 1..6
inline constexpr std::uint32_t kControlId = 0x000;
inline constexpr std::uint32_t kSyncId = 0x080;
inline constexpr std::uint32_t kFaultBaseId = 0x080;  ///< + node (1..6)
inline constexpr std::uint32_t kCommandId = 0x100;
inline constexpr std::uint32_t kFeedbackBaseId = 0x180;   ///< + node
inline constexpr std::uint32_t kHeartbeatBaseId = 0x700;  ///< + node; 0x700 is the controller

inline constexpr int kSyncLength = 2;
inline constexpr int kControlLength = 4;
inline constexpr int kCommandLength = 32;
inline constexpr int kFeedbackLength = 12;
inline constexpr int kHeartbeatLength = 4;
inline constexpr int kFaultLength = 7;

/// Fixed-point units on the wire.
inline constexpr double kPositionUnitRad = 1e-6;   ///< int24: +-8.388 rad
inline constexpr double kVelocityUnitRadS = 1e-3;  ///< int16: +-32.767 rad/s
inline constexpr double kTorqueUnitNm = 1e-2;      ///< int16: +-327.67 N m
inline constexpr std::int32_t kInt24Max = (1 << 23) - 1;

enum class MessageKind : std::uint8_t {
  kUnknown,
  kControl,
  kSync,
  kFault,
  kCommand,
  kFeedback,
  kHeartbeat
};

enum class DecodeStatus : std::uint8_t {
  kOk = 0,
  kWrongId,
  kWrongLength,
  kBadChecksum,
  kBadField,  ///< a field with a value outside its defined set
};

enum class ControlCommand : std::uint8_t { kEnable = 1, kDisable = 2, kResetFault = 3 };

/// Servo node states (HEARTBEAT.state).
enum class NodeState : std::uint8_t {
  kPreOperational = 0,  ///< braked, waiting for CONTROL enable
  kOperational = 1,     ///< following COMMAND frames
  kBraked = 2,          ///< disabled by the controller
  kFault = 3,           ///< braked after a fault; needs CONTROL reset
};

/// Servo fault codes (FAULT.code, HEARTBEAT.fault).
enum class ServoFault : std::uint8_t {
  kNone = 0,
  kWatchdog = 1,           ///< no fresh COMMAND within the watchdog timeout
  kJointLimit = 2,         ///< the joint reached a hard stop
  kCommandOutOfRange = 3,  ///< a setpoint beyond the joint's limits was clamped
  kBadFrame = 4,           ///< a frame with a bad checksum was discarded (informational)
};

/// FEEDBACK.status bits.
inline constexpr std::uint8_t kStatusEnabled = 0x01;
inline constexpr std::uint8_t kStatusBraked = 0x02;
inline constexpr std::uint8_t kStatusFault = 0x04;
inline constexpr std::uint8_t kStatusAtLimit = 0x08;
inline constexpr std::uint8_t kStatusSetpointClamped = 0x10;

struct SyncMsg {
  std::uint8_t seq = 0;
};

struct ControlMsg {
  std::uint8_t seq = 0;
  ControlCommand command = ControlCommand::kDisable;
  std::uint8_t node_mask = 0;  ///< bit (node - 1) set: the command applies to that node
};

struct CommandMsg {
  std::uint8_t seq = 0;
  std::int32_t position_urad[kMaxJoints] = {};    ///< int24 on the wire
  std::int16_t velocity_mrad_s[kMaxJoints] = {};  ///< feed-forward
};

struct FeedbackMsg {
  int node = 1;
  std::uint8_t seq = 0;
  std::uint8_t sync_seq = 0;     ///< the SYNC this sample answers (freshness)
  std::uint8_t command_seq = 0;  ///< the last COMMAND applied
  std::uint8_t status = 0;
  std::int32_t position_urad = 0;
  std::int16_t velocity_mrad_s = 0;
  std::int16_t torque_cnm = 0;
};

struct HeartbeatMsg {
  int node = 0;  ///< 0: controller
  std::uint8_t seq = 0;
  NodeState state = NodeState::kPreOperational;
  ServoFault fault = ServoFault::kNone;
};

struct FaultMsg {
  int node = 1;
  std::uint8_t seq = 0;
  ServoFault code = ServoFault::kNone;
  std::uint8_t detail = 0;
  std::int32_t position_urad = 0;
};

/// What an identifier carries and, for per-node messages, which node. Real-time safe: yes.
inline MessageKind classify(std::uint32_t id, int* node) noexcept {
  *node = 0;
  if (id == kControlId) return MessageKind::kControl;
  if (id == kSyncId) return MessageKind::kSync;
  if (id == kCommandId) return MessageKind::kCommand;
  if (id > kFaultBaseId && id <= kFaultBaseId + kMaxJoints) {
    *node = static_cast<int>(id - kFaultBaseId);
    return MessageKind::kFault;
  }
  if (id > kFeedbackBaseId && id <= kFeedbackBaseId + kMaxJoints) {
    *node = static_cast<int>(id - kFeedbackBaseId);
    return MessageKind::kFeedback;
  }
  if (id >= kHeartbeatBaseId && id <= kHeartbeatBaseId + kMaxJoints) {
    *node = static_cast<int>(id - kHeartbeatBaseId);
    return MessageKind::kHeartbeat;
  }
  return MessageKind::kUnknown;
}

/// Saturating conversions to the wire units (round to nearest). Real-time safe: yes.
inline std::int32_t to_position_urad(double angle_rad) noexcept {
  if (!(angle_rad == angle_rad)) return 0;
  const double units = std::nearbyint(angle_rad / kPositionUnitRad);
  if (units > kInt24Max) return kInt24Max;
  if (units < -kInt24Max) return -kInt24Max;
  return static_cast<std::int32_t>(units);
}
inline std::int16_t to_velocity_mrad_s(double velocity_rad_s) noexcept {
  if (!(velocity_rad_s == velocity_rad_s)) return 0;
  const double units = std::nearbyint(velocity_rad_s / kVelocityUnitRadS);
  if (units > 32767.0) return 32767;
  if (units < -32767.0) return -32767;
  return static_cast<std::int16_t>(units);
}
inline std::int16_t to_torque_cnm(double torque_nm) noexcept {
  if (!(torque_nm == torque_nm)) return 0;
  const double units = std::nearbyint(torque_nm / kTorqueUnitNm);
  if (units > 32767.0) return 32767;
  if (units < -32767.0) return -32767;
  return static_cast<std::int16_t>(units);
}

namespace detail {

inline void put_u16(std::uint8_t* p, std::uint16_t v) noexcept {
  p[0] = static_cast<std::uint8_t>(v & 0xFFu);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
inline void put_i16(std::uint8_t* p, std::int16_t v) noexcept {
  put_u16(p, static_cast<std::uint16_t>(v));
}
inline void put_i24(std::uint8_t* p, std::int32_t v) noexcept {
  const auto u = static_cast<std::uint32_t>(v);
  p[0] = static_cast<std::uint8_t>(u & 0xFFu);
  p[1] = static_cast<std::uint8_t>((u >> 8) & 0xFFu);
  p[2] = static_cast<std::uint8_t>((u >> 16) & 0xFFu);
}
inline std::int16_t get_i16(const std::uint8_t* p) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}
inline std::int32_t get_i24(const std::uint8_t* p) noexcept {
  std::uint32_t u = static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
                    (static_cast<std::uint32_t>(p[2]) << 16);
  if (u & 0x800000u) u |= 0xFF000000u;  // sign-extend
  return static_cast<std::int32_t>(u);
}

/// Starts a frame: zeroed payload of `len` bytes, CAN FD with BRS.
inline void begin(CanFrame& frame, std::uint32_t id, int len) noexcept {
  frame = CanFrame{};
  frame.id = id;
  frame.len = static_cast<std::uint8_t>(len);
  frame.fd = true;
  frame.brs = true;
}

/// Writes the CRC into the last payload byte.
inline void seal(CanFrame& frame) noexcept {
  frame.data[frame.len - 1] = payload_crc(frame.id, frame.data, frame.len - 1u);
}

/// Checks identifier, length and checksum of a received frame.
inline DecodeStatus check(const CanFrame& frame, std::uint32_t id, int len) noexcept {
  if (frame.error || frame.id != id) return DecodeStatus::kWrongId;
  if (frame.len != len) return DecodeStatus::kWrongLength;
  if (frame.data[len - 1] != payload_crc(frame.id, frame.data, len - 1u))
    return DecodeStatus::kBadChecksum;
  return DecodeStatus::kOk;
}

inline bool valid_node(int node) noexcept {
  return node >= 1 && node <= kMaxJoints;
}

}  // namespace detail

// Encoders never fail for messages built from valid fields (nodes 1..6); they return false for
// an invalid node number. Decoders return kOk only for a frame that the matching encoder can
// produce. All are real-time safe: yes.

inline void encode(const SyncMsg& msg, CanFrame& frame) noexcept {
  detail::begin(frame, kSyncId, kSyncLength);
  frame.data[0] = msg.seq;
  detail::seal(frame);
}

inline DecodeStatus decode(const CanFrame& frame, SyncMsg& msg) noexcept {
  const DecodeStatus status = detail::check(frame, kSyncId, kSyncLength);
  if (status != DecodeStatus::kOk) return status;
  msg.seq = frame.data[0];
  return DecodeStatus::kOk;
}

inline void encode(const ControlMsg& msg, CanFrame& frame) noexcept {
  detail::begin(frame, kControlId, kControlLength);
  frame.data[0] = msg.seq;
  frame.data[1] = static_cast<std::uint8_t>(msg.command);
  frame.data[2] = msg.node_mask;
  detail::seal(frame);
}

inline DecodeStatus decode(const CanFrame& frame, ControlMsg& msg) noexcept {
  const DecodeStatus status = detail::check(frame, kControlId, kControlLength);
  if (status != DecodeStatus::kOk) return status;
  const std::uint8_t command = frame.data[1];
  if (command < 1 || command > 3) return DecodeStatus::kBadField;
  if ((frame.data[2] & 0xC0u) != 0) return DecodeStatus::kBadField;  // nodes 7, 8 do not exist
  msg.seq = frame.data[0];
  msg.command = static_cast<ControlCommand>(command);
  msg.node_mask = frame.data[2];
  return DecodeStatus::kOk;
}

/// COMMAND layout: seq, 6 x int24 position [urad], 6 x int16 velocity [mrad/s], crc.
inline void encode(const CommandMsg& msg, CanFrame& frame) noexcept {
  detail::begin(frame, kCommandId, kCommandLength);
  frame.data[0] = msg.seq;
  for (int j = 0; j < kMaxJoints; ++j) {
    std::int32_t p = msg.position_urad[j];
    if (p > kInt24Max) p = kInt24Max;
    if (p < -kInt24Max) p = -kInt24Max;
    detail::put_i24(frame.data + 1 + 3 * j, p);
    detail::put_i16(frame.data + 19 + 2 * j, msg.velocity_mrad_s[j]);
  }
  detail::seal(frame);
}

inline DecodeStatus decode(const CanFrame& frame, CommandMsg& msg) noexcept {
  const DecodeStatus status = detail::check(frame, kCommandId, kCommandLength);
  if (status != DecodeStatus::kOk) return status;
  msg.seq = frame.data[0];
  for (int j = 0; j < kMaxJoints; ++j) {
    msg.position_urad[j] = detail::get_i24(frame.data + 1 + 3 * j);
    if (msg.position_urad[j] < -kInt24Max) return DecodeStatus::kBadField;
    msg.velocity_mrad_s[j] = detail::get_i16(frame.data + 19 + 2 * j);
  }
  return DecodeStatus::kOk;
}

/// FEEDBACK layout: seq, sync_seq, command_seq, status, int24 position, int16 velocity,
/// int16 torque, crc.
inline bool encode(const FeedbackMsg& msg, CanFrame& frame) noexcept {
  if (!detail::valid_node(msg.node)) return false;
  detail::begin(frame, kFeedbackBaseId + static_cast<std::uint32_t>(msg.node), kFeedbackLength);
  frame.data[0] = msg.seq;
  frame.data[1] = msg.sync_seq;
  frame.data[2] = msg.command_seq;
  frame.data[3] = msg.status;
  std::int32_t p = msg.position_urad;
  if (p > kInt24Max) p = kInt24Max;
  if (p < -kInt24Max) p = -kInt24Max;
  detail::put_i24(frame.data + 4, p);
  detail::put_i16(frame.data + 7, msg.velocity_mrad_s);
  detail::put_i16(frame.data + 9, msg.torque_cnm);
  detail::seal(frame);
  return true;
}

inline DecodeStatus decode(const CanFrame& frame, FeedbackMsg& msg) noexcept {
  int node = 0;
  if (classify(frame.id, &node) != MessageKind::kFeedback) return DecodeStatus::kWrongId;
  const DecodeStatus status = detail::check(frame, frame.id, kFeedbackLength);
  if (status != DecodeStatus::kOk) return status;
  if ((frame.data[3] & 0xE0u) != 0) return DecodeStatus::kBadField;
  const std::int32_t p = detail::get_i24(frame.data + 4);
  if (p < -kInt24Max) return DecodeStatus::kBadField;
  msg.node = node;
  msg.seq = frame.data[0];
  msg.sync_seq = frame.data[1];
  msg.command_seq = frame.data[2];
  msg.status = frame.data[3];
  msg.position_urad = p;
  msg.velocity_mrad_s = detail::get_i16(frame.data + 7);
  msg.torque_cnm = detail::get_i16(frame.data + 9);
  return DecodeStatus::kOk;
}

inline bool encode(const HeartbeatMsg& msg, CanFrame& frame) noexcept {
  if (msg.node != 0 && !detail::valid_node(msg.node)) return false;
  detail::begin(frame, kHeartbeatBaseId + static_cast<std::uint32_t>(msg.node), kHeartbeatLength);
  frame.data[0] = msg.seq;
  frame.data[1] = static_cast<std::uint8_t>(msg.state);
  frame.data[2] = static_cast<std::uint8_t>(msg.fault);
  detail::seal(frame);
  return true;
}

inline DecodeStatus decode(const CanFrame& frame, HeartbeatMsg& msg) noexcept {
  int node = 0;
  if (classify(frame.id, &node) != MessageKind::kHeartbeat) return DecodeStatus::kWrongId;
  const DecodeStatus status = detail::check(frame, frame.id, kHeartbeatLength);
  if (status != DecodeStatus::kOk) return status;
  if (frame.data[1] > 3 || frame.data[2] > 4) return DecodeStatus::kBadField;
  msg.node = node;
  msg.seq = frame.data[0];
  msg.state = static_cast<NodeState>(frame.data[1]);
  msg.fault = static_cast<ServoFault>(frame.data[2]);
  return DecodeStatus::kOk;
}

inline bool encode(const FaultMsg& msg, CanFrame& frame) noexcept {
  if (!detail::valid_node(msg.node)) return false;
  detail::begin(frame, kFaultBaseId + static_cast<std::uint32_t>(msg.node), kFaultLength);
  frame.data[0] = msg.seq;
  frame.data[1] = static_cast<std::uint8_t>(msg.code);
  frame.data[2] = msg.detail;
  std::int32_t p = msg.position_urad;
  if (p > kInt24Max) p = kInt24Max;
  if (p < -kInt24Max) p = -kInt24Max;
  detail::put_i24(frame.data + 3, p);
  detail::seal(frame);
  return true;
}

inline DecodeStatus decode(const CanFrame& frame, FaultMsg& msg) noexcept {
  int node = 0;
  if (classify(frame.id, &node) != MessageKind::kFault) return DecodeStatus::kWrongId;
  const DecodeStatus status = detail::check(frame, frame.id, kFaultLength);
  if (status != DecodeStatus::kOk) return status;
  if (frame.data[1] < 1 || frame.data[1] > 4) return DecodeStatus::kBadField;
  const std::int32_t p = detail::get_i24(frame.data + 3);
  if (p < -kInt24Max) return DecodeStatus::kBadField;
  msg.node = node;
  msg.seq = frame.data[0];
  msg.code = static_cast<ServoFault>(frame.data[1]);
  msg.detail = frame.data[2];
  msg.position_urad = p;
  return DecodeStatus::kOk;
}

/// Text for a decode status (for reports). Real-time safe: yes.
inline const char* to_string(DecodeStatus status) noexcept {
  switch (status) {
    case DecodeStatus::kOk:
      return "ok";
    case DecodeStatus::kWrongId:
      return "wrong identifier";
    case DecodeStatus::kWrongLength:
      return "wrong length";
    case DecodeStatus::kBadChecksum:
      return "bad checksum";
    case DecodeStatus::kBadField:
      return "field out of range";
  }
  return "?";
}

}  // namespace bmds::fw
