// Protocol encode/decode: round trips over random messages, and adversarial frames (every
// single-bit flip, truncation, wrong identifiers, random garbage) that must never decode.
#include <catch2/catch.hpp>
#include <cstring>

#include "bmds/firmware_sim/crc8.hpp"
#include "bmds/firmware_sim/protocol.hpp"
#include "bmds/runtime/random.hpp"

using namespace bmds::fw;

namespace {

std::int32_t random_i24(bmds::Random<bmds::SplitMix64>& rng) {
  return static_cast<std::int32_t>(rng.next() % (2u * kInt24Max + 1u)) - kInt24Max;
}
std::int16_t random_i16(bmds::Random<bmds::SplitMix64>& rng) {
  return static_cast<std::int16_t>(static_cast<std::int32_t>(rng.next() % 65535u) - 32767);
}
std::uint8_t random_u8(bmds::Random<bmds::SplitMix64>& rng) {
  return static_cast<std::uint8_t>(rng.next());
}

/// Decodes `frame` as every message type; returns how many accepted it.
int accepted_by_any(const CanFrame& frame) {
  int n = 0;
  SyncMsg s;
  ControlMsg c;
  CommandMsg m;
  FeedbackMsg f;
  HeartbeatMsg h;
  FaultMsg x;
  n += decode(frame, s) == DecodeStatus::kOk;
  n += decode(frame, c) == DecodeStatus::kOk;
  n += decode(frame, m) == DecodeStatus::kOk;
  n += decode(frame, f) == DecodeStatus::kOk;
  n += decode(frame, h) == DecodeStatus::kOk;
  n += decode(frame, x) == DecodeStatus::kOk;
  return n;
}

/// Every single-bit flip of the payload must be caught (CRC-8 detects all 1-bit errors).
void require_bit_flips_rejected(const CanFrame& good) {
  for (int byte = 0; byte < good.len; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      CanFrame bad = good;
      bad.data[byte] = static_cast<std::uint8_t>(bad.data[byte] ^ (1u << bit));
      INFO("id " << good.id << " byte " << byte << " bit " << bit);
      REQUIRE(accepted_by_any(bad) == 0);
    }
  }
  for (int len = 0; len <= 64; ++len) {  // every other length
    if (len == good.len) continue;
    CanFrame bad = good;
    bad.len = static_cast<std::uint8_t>(len);
    REQUIRE(accepted_by_any(bad) == 0);
  }
  for (std::uint32_t id = 0; id < 0x800; ++id) {  // the payload under any other identifier
    if (id == good.id) continue;
    CanFrame bad = good;
    bad.id = id;
    REQUIRE(accepted_by_any(bad) == 0);
  }
  CanFrame error = good;
  error.error = true;
  REQUIRE(accepted_by_any(error) == 0);
}

}  // namespace

TEST_CASE("CRC-8/AUTOSAR check value") {
  const std::uint8_t text[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  REQUIRE(crc8(text, 9) == 0xDF);
  const std::uint8_t zeros[4] = {0, 0, 0, 0};
  REQUIRE(crc8(zeros, 4) == 0x12);
}

TEST_CASE("every message round-trips and every corruption is rejected") {
  const std::uint64_t seed = 4242;
  INFO("seed " << seed);
  bmds::Random<bmds::SplitMix64> rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    CanFrame frame;
    SyncMsg sync{random_u8(rng)}, sync_out;
    encode(sync, frame);
    REQUIRE(frame.len == kSyncLength);
    REQUIRE(decode(frame, sync_out) == DecodeStatus::kOk);
    REQUIRE(sync_out.seq == sync.seq);
    if (trial < 5) require_bit_flips_rejected(frame);

    ControlMsg control{random_u8(rng), static_cast<ControlCommand>(1 + rng.next() % 3),
                       static_cast<std::uint8_t>(rng.next() % 64)};
    ControlMsg control_out;
    encode(control, frame);
    REQUIRE(decode(frame, control_out) == DecodeStatus::kOk);
    REQUIRE(control_out.seq == control.seq);
    REQUIRE(control_out.command == control.command);
    REQUIRE(control_out.node_mask == control.node_mask);
    if (trial < 5) require_bit_flips_rejected(frame);

    CommandMsg cmd, cmd_out;
    cmd.seq = random_u8(rng);
    for (int j = 0; j < kMaxJoints; ++j) {
      cmd.position_urad[j] = random_i24(rng);
      cmd.velocity_mrad_s[j] = random_i16(rng);
    }
    encode(cmd, frame);
    REQUIRE(frame.len == kCommandLength);
    REQUIRE(decode(frame, cmd_out) == DecodeStatus::kOk);
    REQUIRE(cmd_out.seq == cmd.seq);
    for (int j = 0; j < kMaxJoints; ++j) {
      REQUIRE(cmd_out.position_urad[j] == cmd.position_urad[j]);
      REQUIRE(cmd_out.velocity_mrad_s[j] == cmd.velocity_mrad_s[j]);
    }
    if (trial < 5) require_bit_flips_rejected(frame);

    FeedbackMsg fb, fb_out;
    fb.node = 1 + static_cast<int>(rng.next() % 6);
    fb.seq = random_u8(rng);
    fb.sync_seq = random_u8(rng);
    fb.command_seq = random_u8(rng);
    fb.status = static_cast<std::uint8_t>(rng.next() % 32);
    fb.position_urad = random_i24(rng);
    fb.velocity_mrad_s = random_i16(rng);
    fb.torque_cnm = random_i16(rng);
    REQUIRE(encode(fb, frame));
    REQUIRE(frame.id == kFeedbackBaseId + static_cast<std::uint32_t>(fb.node));
    REQUIRE(decode(frame, fb_out) == DecodeStatus::kOk);
    REQUIRE(fb_out.node == fb.node);
    REQUIRE(fb_out.seq == fb.seq);
    REQUIRE(fb_out.sync_seq == fb.sync_seq);
    REQUIRE(fb_out.command_seq == fb.command_seq);
    REQUIRE(fb_out.status == fb.status);
    REQUIRE(fb_out.position_urad == fb.position_urad);
    REQUIRE(fb_out.velocity_mrad_s == fb.velocity_mrad_s);
    REQUIRE(fb_out.torque_cnm == fb.torque_cnm);
    if (trial < 5) require_bit_flips_rejected(frame);

    HeartbeatMsg hb, hb_out;
    hb.node = static_cast<int>(rng.next() % 7);
    hb.seq = random_u8(rng);
    hb.state = static_cast<NodeState>(rng.next() % 4);
    hb.fault = static_cast<ServoFault>(rng.next() % 5);
    REQUIRE(encode(hb, frame));
    REQUIRE(decode(frame, hb_out) == DecodeStatus::kOk);
    REQUIRE(hb_out.node == hb.node);
    REQUIRE(hb_out.seq == hb.seq);
    REQUIRE(hb_out.state == hb.state);
    REQUIRE(hb_out.fault == hb.fault);
    if (trial < 5) require_bit_flips_rejected(frame);

    FaultMsg fm, fm_out;
    fm.node = 1 + static_cast<int>(rng.next() % 6);
    fm.seq = random_u8(rng);
    fm.code = static_cast<ServoFault>(1 + rng.next() % 4);
    fm.detail = random_u8(rng);
    fm.position_urad = random_i24(rng);
    REQUIRE(encode(fm, frame));
    REQUIRE(decode(frame, fm_out) == DecodeStatus::kOk);
    REQUIRE(fm_out.node == fm.node);
    REQUIRE(fm_out.code == fm.code);
    REQUIRE(fm_out.detail == fm.detail);
    REQUIRE(fm_out.position_urad == fm.position_urad);
    if (trial < 5) require_bit_flips_rejected(frame);
  }
}

TEST_CASE("encoders refuse invalid nodes and saturate out-of-range values") {
  CanFrame frame;
  FeedbackMsg fb;
  fb.node = 0;
  REQUIRE_FALSE(encode(fb, frame));
  fb.node = 7;
  REQUIRE_FALSE(encode(fb, frame));
  HeartbeatMsg hb;
  hb.node = 7;
  REQUIRE_FALSE(encode(hb, frame));
  REQUIRE(to_position_urad(100.0) == kInt24Max);
  REQUIRE(to_position_urad(-100.0) == -kInt24Max);
  REQUIRE(to_position_urad(std::nan("")) == 0);
  REQUIRE(to_velocity_mrad_s(1e9) == 32767);
  REQUIRE(to_velocity_mrad_s(-1e9) == -32767);
  REQUIRE(to_position_urad(1.2345674) == 1234567);
  CommandMsg cmd, out;
  cmd.position_urad[2] = 1 << 26;  // beyond int24: saturates instead of wrapping
  encode(cmd, frame);
  REQUIRE(decode(frame, out) == DecodeStatus::kOk);
  REQUIRE(out.position_urad[2] == kInt24Max);
}

TEST_CASE("valid checksums over invalid field values are still rejected") {
  CanFrame frame;
  ControlMsg control{1, ControlCommand::kEnable, 0x3F}, out;
  encode(control, frame);
  frame.data[1] = 9;  // no such command, checksum recomputed
  frame.data[3] = payload_crc(frame.id, frame.data, 3);
  REQUIRE(decode(frame, out) == DecodeStatus::kBadField);
  FeedbackMsg fb;
  encode(fb, frame);
  frame.data[4] = 0x00;
  frame.data[5] = 0x00;
  frame.data[6] = 0x80;  // int24 minimum -2^23 is not a value encoders produce
  frame.data[11] = payload_crc(frame.id, frame.data, 11);
  FeedbackMsg fb_out;
  REQUIRE(decode(frame, fb_out) == DecodeStatus::kBadField);
}

TEST_CASE("random garbage frames never decode") {
  const std::uint64_t seed = 99;
  INFO("seed " << seed);
  bmds::Random<bmds::SplitMix64> rng(seed);
  int accepted = 0;
  for (int i = 0; i < 200000; ++i) {
    CanFrame frame;
    // Identifiers and lengths that our protocol uses, so only the checksum and the field
    // checks protect us.
    const std::uint32_t ids[] = {0x000, 0x080, 0x100, 0x181, 0x186, 0x700, 0x703, 0x082};
    const std::uint8_t lens[] = {4, 2, 32, 12, 12, 4, 4, 7};
    const std::size_t pick = rng.next() % 8;
    frame.id = ids[pick];
    frame.len = lens[pick];
    for (int b = 0; b < frame.len; ++b) frame.data[b] = static_cast<std::uint8_t>(rng.next());
    accepted += accepted_by_any(frame);
  }
  // A random payload passes an 8-bit CRC with probability 1/256 (~780 of 200000); the field
  // checks cut that down further. Both bounds fail for a broken CRC (constant or absent).
  INFO("accepted " << accepted);
  REQUIRE(accepted < 1000);
  REQUIRE(accepted > 200);
}
