// The bundled example: noisy demonstrations of an analytic 2-D curve, generated in the repo so
// that the main job runs without the LASA dataset; and a CSV writer for demonstrations.
#pragma once

#include <cstdint>
#include <string>

#include "bmds/trainer/demonstration.hpp"

namespace bmds::trainer {

/// `num_demos` (1..1000) demonstrations of a quarter spiral about 40 units long that ends
/// exactly at the origin: nearby starts around (-30, 0), a bell-shaped speed profile that
/// starts at rest and ends slowly but not at rest, small smooth noise, 600-900 samples at a
/// uniform 5 ms, velocities the exact time derivative of the positions. Same seed -> same bits
/// (on one platform: the curve uses std::sin/std::cos; the randomness is libm-free).
/// Throws std::invalid_argument for num_demos out of range.
Demonstrations make_example_demonstrations(std::uint64_t seed, int num_demos = 5);

/// Writes the CSV format of docs/input-formats.md with columns demo,t,x1..xd[,v1..vd] (demo =
/// 1..N, numbers with 17 significant digits, so load_csv reads back the same bits), atomically
/// (complete or absent). Velocities are written when every demo has them. Throws
/// std::invalid_argument for an empty set or inconsistent shapes, std::runtime_error on I/O.
void write_demonstrations_csv(const Demonstrations& demos, const std::string& path);

}  // namespace bmds::trainer
