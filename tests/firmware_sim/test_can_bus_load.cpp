// Bus load of the protocol at 1 kHz with 6 joints, worst-case stuffing, and the frame-length
// arithmetic against hand-computed values.
#include <catch2/catch.hpp>
#include <iostream>

#include "bmds/firmware_sim/bus_load.hpp"

using namespace bmds::fw;

TEST_CASE("classical frame lengths match the textbook worst case") {
  // 8 data bytes: 111 bits without stuffing, 24 stuff bits worst case -> 135.
  REQUIRE(classical_frame_bits(8).nominal_bits == 135);
  REQUIRE(classical_frame_bits(8).stuff_bits == 24);
  // 0 data bytes: 47 bits + 8 stuff bits.
  REQUIRE(classical_frame_bits(0).nominal_bits == 55);
}

TEST_CASE("CAN FD frame lengths") {
  const FrameBits b12 = fd_frame_bits(12, true);
  // arbitration 17 + 4 stuff + tail 13 nominal; 5 + 96 + (29 - 4) + 4 + 17 + 6 data.
  REQUIRE(b12.nominal_bits == 34);
  REQUIRE(b12.data_bits == 153);
  const FrameBits b32 = fd_frame_bits(32, true);
  REQUIRE(b32.data_bits == 5 + 256 + (69 - 4) + 4 + 21 + 7);
  const FrameBits plain = fd_frame_bits(12, false);  // no BRS: everything nominal
  REQUIRE(plain.data_bits == 0);
  REQUIRE(plain.nominal_bits == b12.nominal_bits + b12.data_bits);
}

TEST_CASE("6 joints at 1 kHz stay under 70% of the bus") {
  const Bitrates rates;  // 1 Mbit/s nominal, 5 Mbit/s data
  const LoadReport fd = compute_load(protocol_schedule(6, 1000.0, 10.0), rates);
  const LoadReport cc = compute_load(classical_schedule(6, 1000.0, 10.0), Bitrates{1e6, 1e6});
  std::cout << "CAN FD (chosen):\n" << format_load_report(fd, rates);
  std::cout << "classical CAN (rejected):\n" << format_load_report(cc, Bitrates{1e6, 1e6});
  REQUIRE(fd.load_fraction < 0.70);
  REQUIRE(cc.load_fraction > 1.0);  // why the protocol is CAN FD (docs/can-protocol.md)
  // At a 2 Mbit/s data phase the same traffic does not fit: 5 Mbit/s is required.
  REQUIRE(compute_load(protocol_schedule(6, 1000.0, 10.0), Bitrates{1e6, 2e6}).load_fraction >
          0.70);
}
