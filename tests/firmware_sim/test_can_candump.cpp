// candump log lines: format, round trip, malformed input.
#include <catch2/catch.hpp>
#include <string>

#include "bmds/firmware_sim/candump_log.hpp"
#include "bmds/firmware_sim/protocol.hpp"
#include "bmds/runtime/random.hpp"

using namespace bmds::fw;

TEST_CASE("candump lines have the can-utils format") {
  CanFrame frame;
  encode(SyncMsg{7}, frame);
  char line[192];
  REQUIRE(format_candump_line(frame, 1234567, "vcan0", line, sizeof line) > 0);
  const std::string expected = std::string("(0000000001.234567) vcan0 080##107") +
                               "0123456789ABCDEF"[frame.data[1] >> 4] +
                               "0123456789ABCDEF"[frame.data[1] & 15];
  REQUIRE(std::string(line) == expected);
  CanFrame classic;
  classic.fd = false;
  classic.brs = false;
  classic.id = 0x123;
  classic.len = 2;
  classic.data[0] = 0xDE;
  classic.data[1] = 0xAD;
  format_candump_line(classic, 5, "can0", line, sizeof line);
  REQUIRE(std::string(line) == "(0000000000.000005) can0 123#DEAD");
  CanFrame error;
  error.error = true;
  error.fd = false;
  error.id = 0x40;
  error.len = 8;
  format_candump_line(error, 0, "can0", line, sizeof line);
  REQUIRE(std::string(line) == "(0000000000.000000) can0 20000040#0000000000000000");
}

TEST_CASE("candump lines round-trip") {
  const std::uint64_t seed = 5;
  INFO("seed " << seed);
  bmds::Random<bmds::SplitMix64> rng(seed);
  const int lens[] = {0, 1, 8, 12, 32, 64};
  for (int i = 0; i < 2000; ++i) {
    CanFrame frame;
    frame.id = static_cast<std::uint32_t>(rng.next() % 0x800);
    frame.fd = rng.next() % 2 == 0;
    frame.brs = frame.fd && rng.next() % 2 == 0;
    frame.len = static_cast<std::uint8_t>(frame.fd ? lens[rng.next() % 6] : rng.next() % 9);
    for (int b = 0; b < frame.len; ++b) frame.data[b] = static_cast<std::uint8_t>(rng.next());
    const std::uint64_t ts = rng.next() % 4000000000000ull;
    char line[192];
    REQUIRE(format_candump_line(frame, ts, "vcan0", line, sizeof line) > 0);
    CanFrame back;
    std::uint64_t ts_back = 0;
    std::string iface;
    REQUIRE(parse_candump_line(line, back, ts_back, iface));
    REQUIRE(iface == "vcan0");
    REQUIRE(ts_back == ts);
    REQUIRE(back.id == frame.id);
    REQUIRE(back.fd == frame.fd);
    REQUIRE(back.brs == frame.brs);
    REQUIRE(back.len == frame.len);
    for (int b = 0; b < frame.len; ++b) REQUIRE(back.data[b] == frame.data[b]);
  }
}

TEST_CASE("malformed candump lines are rejected") {
  CanFrame f;
  std::uint64_t ts;
  std::string iface;
  const char* bad[] = {"",
                       "(1.000000 vcan0 123#00",
                       "(1.00000) vcan0 123#00",
                       "(1.000000) vcan0 1234#00",
                       "(1.000000) vcan0 123#0",
                       "(1.000000) vcan0 123#0G",
                       "(1.000000) vcan0 800#00",
                       "(1.000000) vcan0 123##100000000000000000000",  // 9 bytes: not FD len
                       "(1.000000) vcan0 123#000000000000000000",      // 9 bytes classical
                       "(1.000000) vcan0 12345678#00",                 // extended id, not ours
                       "(1.000000)  123#00",
                       "(x.000000) vcan0 123#00"};
  for (const char* line : bad) {
    INFO(line);
    REQUIRE_FALSE(parse_candump_line(line, f, ts, iface));
  }
}
