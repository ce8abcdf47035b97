// What the demonstration readers accept (docs/input-formats.md, "Limits"). Each limit is
// checked before the memory it guards is allocated, so a hostile or damaged file costs at
// most a few hundred MB and a fraction of a second before it is refused.
#pragma once

#include <cstddef>

namespace bmds::trainer {

inline constexpr std::size_t kMaxInputFileBytes = std::size_t{64} << 20;  ///< one .mat or CSV
inline constexpr std::size_t kMaxLineBytes = std::size_t{64} << 10;       ///< one CSV line
inline constexpr int kMaxDemos = 1000;                                    ///< over all inputs
inline constexpr long kMaxSamplesPerDemo = 100000;
/// Numbers loaded (positions, velocities, time stamps) over all inputs: 64 MiB of doubles.
inline constexpr long kMaxValues = 1L << 23;
/// |position|, |velocity| and |time| at most this: squares and sums stay far from overflow.
inline constexpr double kMaxAbsValue = 1e15;
/// Consecutive time stamps at least this far apart [s] (speeds from differences stay finite).
inline constexpr double kMinTimeStep = 1e-9;
// .mat files: bytes after inflating compressed variables, nesting, arrays per file.
inline constexpr std::size_t kMaxMatInflatedBytes = std::size_t{64} << 20;
inline constexpr int kMaxMatDepth = 8;
inline constexpr long kMaxMatArrays = 65536;

}  // namespace bmds::trainer
