// firmware_sim/bmds_joints.dbc describes exactly what protocol.hpp puts on the wire: every
// message's identifier and length, and every signal decoded from encoded frames with the DBC's
// own bit positions, signs and scales equals the encoder's field.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "bmds/firmware_sim/protocol.hpp"
#include "bmds/runtime/random.hpp"

using namespace bmds::fw;

namespace {

struct Signal {
  int start = 0, length = 0;
  bool is_signed = false;
  double scale = 1, offset = 0;
};
struct Message {
  std::uint32_t id = 0;
  int length = 0;
  std::map<std::string, Signal> signals;
};

std::map<std::string, Message> read_dbc(const std::string& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  std::map<std::string, Message> messages;
  std::string line, current;
  while (std::getline(in, line)) {
    std::istringstream ss(line);
    std::string tag;
    ss >> tag;
    if (tag == "BO_") {
      Message m;
      std::string name, tx;
      char colon;
      ss >> m.id >> name >> m.length >> tx;
      REQUIRE(name.back() == ':');
      (void)colon;
      name.pop_back();
      current = name;
      messages[name] = m;
    } else if (tag == "SG_") {
      std::string name, colon, layout, factors;
      ss >> name >> colon >> layout >> factors;
      Signal s;
      REQUIRE(std::sscanf(layout.c_str(), "%d|%d@1", &s.start, &s.length) == 2);
      REQUIRE(layout.find("@1") != std::string::npos);  // little-endian only
      s.is_signed = layout.back() == '-';
      REQUIRE(std::sscanf(factors.c_str(), "(%lf,%lf)", &s.scale, &s.offset) == 2);
      messages[current].signals[name] = s;
    }
  }
  return messages;
}

double extract(const CanFrame& f, const Signal& s) {
  std::uint64_t raw = 0;
  for (int b = 0; b < s.length; ++b) {
    const int bit = s.start + b;
    if ((f.data[bit / 8] >> (bit % 8)) & 1u) raw |= (1ull << b);
  }
  double value = static_cast<double>(raw);
  if (s.is_signed && (raw >> (s.length - 1)) & 1u) value -= std::ldexp(1.0, s.length);
  return value * s.scale + s.offset;
}

double sig(const Message& m, const CanFrame& f, const std::string& name) {
  INFO("signal " << name);
  REQUIRE(m.signals.count(name) == 1);
  return extract(f, m.signals.at(name));
}

}  // namespace

TEST_CASE("the DBC file matches the encoder") {
  const auto dbc = read_dbc(BMDS_DBC_PATH);
  REQUIRE(dbc.at("CONTROL").id == kControlId);
  REQUIRE(dbc.at("CONTROL").length == kControlLength);
  REQUIRE(dbc.at("SYNC").id == kSyncId);
  REQUIRE(dbc.at("SYNC").length == kSyncLength);
  REQUIRE(dbc.at("COMMAND").id == kCommandId);
  REQUIRE(dbc.at("COMMAND").length == kCommandLength);
  REQUIRE(dbc.at("HEARTBEAT_CONTROLLER").id == kHeartbeatBaseId);
  for (int n = 1; n <= kMaxJoints; ++n) {
    const std::string s = std::to_string(n);
    REQUIRE(dbc.at("FEEDBACK_" + s).id == kFeedbackBaseId + static_cast<std::uint32_t>(n));
    REQUIRE(dbc.at("FEEDBACK_" + s).length == kFeedbackLength);
    REQUIRE(dbc.at("FAULT_" + s).id == kFaultBaseId + static_cast<std::uint32_t>(n));
    REQUIRE(dbc.at("FAULT_" + s).length == kFaultLength);
    REQUIRE(dbc.at("HEARTBEAT_" + s).id == kHeartbeatBaseId + static_cast<std::uint32_t>(n));
    REQUIRE(dbc.at("HEARTBEAT_" + s).length == kHeartbeatLength);
  }
  REQUIRE(dbc.size() == 3 + 1 + 3 * kMaxJoints);

  const std::uint64_t seed = 77;
  INFO("seed " << seed);
  bmds::Random<bmds::SplitMix64> rng(seed);
  for (int trial = 0; trial < 100; ++trial) {
    CanFrame f;
    CommandMsg cmd;
    cmd.seq = static_cast<std::uint8_t>(rng.next());
    for (int j = 0; j < kMaxJoints; ++j) {
      cmd.position_urad[j] = static_cast<std::int32_t>(rng.next() % 16000000) - 8000000;
      cmd.velocity_mrad_s[j] =
          static_cast<std::int16_t>(static_cast<int>(rng.next() % 60000) - 30000);
    }
    encode(cmd, f);
    const Message& c = dbc.at("COMMAND");
    REQUIRE(sig(c, f, "Seq") == cmd.seq);
    for (int j = 0; j < kMaxJoints; ++j) {
      const std::string s = std::to_string(j + 1);
      REQUIRE(sig(c, f, "Position" + s) == Approx(cmd.position_urad[j] * 1e-6).margin(1e-12));
      REQUIRE(sig(c, f, "Velocity" + s) == Approx(cmd.velocity_mrad_s[j] * 1e-3).margin(1e-12));
    }
    REQUIRE(sig(c, f, "Crc") == f.data[kCommandLength - 1]);

    FeedbackMsg fb;
    fb.node = 1 + static_cast<int>(rng.next() % 6);
    fb.seq = static_cast<std::uint8_t>(rng.next());
    fb.sync_seq = static_cast<std::uint8_t>(rng.next());
    fb.command_seq = static_cast<std::uint8_t>(rng.next());
    fb.status = static_cast<std::uint8_t>(rng.next() % 32);
    fb.position_urad = static_cast<std::int32_t>(rng.next() % 16000000) - 8000000;
    fb.velocity_mrad_s = static_cast<std::int16_t>(static_cast<int>(rng.next() % 60000) - 30000);
    fb.torque_cnm = static_cast<std::int16_t>(static_cast<int>(rng.next() % 60000) - 30000);
    encode(fb, f);
    const Message& m = dbc.at("FEEDBACK_" + std::to_string(fb.node));
    REQUIRE(sig(m, f, "Seq") == fb.seq);
    REQUIRE(sig(m, f, "SyncSeq") == fb.sync_seq);
    REQUIRE(sig(m, f, "CommandSeq") == fb.command_seq);
    REQUIRE(sig(m, f, "Enabled") == ((fb.status & kStatusEnabled) ? 1 : 0));
    REQUIRE(sig(m, f, "Braked") == ((fb.status & kStatusBraked) ? 1 : 0));
    REQUIRE(sig(m, f, "Fault") == ((fb.status & kStatusFault) ? 1 : 0));
    REQUIRE(sig(m, f, "AtLimit") == ((fb.status & kStatusAtLimit) ? 1 : 0));
    REQUIRE(sig(m, f, "SetpointClamped") == ((fb.status & kStatusSetpointClamped) ? 1 : 0));
    REQUIRE(sig(m, f, "Position") == Approx(fb.position_urad * 1e-6).margin(1e-12));
    REQUIRE(sig(m, f, "Velocity") == Approx(fb.velocity_mrad_s * 1e-3).margin(1e-12));
    REQUIRE(sig(m, f, "Torque") == Approx(fb.torque_cnm * 1e-2).margin(1e-12));
    REQUIRE(sig(m, f, "Crc") == f.data[kFeedbackLength - 1]);

    FaultMsg fm;
    fm.node = 1 + static_cast<int>(rng.next() % 6);
    fm.seq = static_cast<std::uint8_t>(rng.next());
    fm.code = static_cast<ServoFault>(1 + rng.next() % 4);
    fm.detail = static_cast<std::uint8_t>(rng.next());
    fm.position_urad = static_cast<std::int32_t>(rng.next() % 16000000) - 8000000;
    encode(fm, f);
    const Message& x = dbc.at("FAULT_" + std::to_string(fm.node));
    REQUIRE(sig(x, f, "Seq") == fm.seq);
    REQUIRE(sig(x, f, "Code") == static_cast<int>(fm.code));
    REQUIRE(sig(x, f, "Detail") == fm.detail);
    REQUIRE(sig(x, f, "Position") == Approx(fm.position_urad * 1e-6).margin(1e-12));
    REQUIRE(sig(x, f, "Crc") == f.data[kFaultLength - 1]);

    HeartbeatMsg hb;
    hb.node = static_cast<int>(rng.next() % 7);
    hb.seq = static_cast<std::uint8_t>(rng.next());
    hb.state = static_cast<NodeState>(rng.next() % 4);
    hb.fault = static_cast<ServoFault>(rng.next() % 5);
    encode(hb, f);
    const Message& h = dbc.at(hb.node == 0 ? std::string("HEARTBEAT_CONTROLLER")
                                           : "HEARTBEAT_" + std::to_string(hb.node));
    REQUIRE(sig(h, f, "Seq") == hb.seq);
    REQUIRE(sig(h, f, "State") == static_cast<int>(hb.state));
    REQUIRE(sig(h, f, "Fault") == static_cast<int>(hb.fault));
    REQUIRE(sig(h, f, "Crc") == f.data[kHeartbeatLength - 1]);

    ControlMsg ctl{static_cast<std::uint8_t>(rng.next()),
                   static_cast<ControlCommand>(1 + rng.next() % 3),
                   static_cast<std::uint8_t>(rng.next() % 64)};
    encode(ctl, f);
    const Message& k = dbc.at("CONTROL");
    REQUIRE(sig(k, f, "Seq") == ctl.seq);
    REQUIRE(sig(k, f, "Command") == static_cast<int>(ctl.command));
    REQUIRE(sig(k, f, "NodeMask") == ctl.node_mask);
    REQUIRE(sig(k, f, "Crc") == f.data[kControlLength - 1]);

    SyncMsg sync{static_cast<std::uint8_t>(rng.next())};
    encode(sync, f);
    REQUIRE(sig(dbc.at("SYNC"), f, "Seq") == sync.seq);
    REQUIRE(sig(dbc.at("SYNC"), f, "Crc") == f.data[kSyncLength - 1]);
  }
}
