// C++17 hexadecimal floating-point literals: exact, so a generated header holds the very bits
// the generator computed (a decimal literal with too few digits would round).
#pragma once

#include <string>

namespace bmds::codegen {

/// "0x1.921fb54442d18p+1" for pi; "-0x0p+0" for -0.0. Throws std::invalid_argument for NaN/Inf.
std::string hex_literal(double value);

/// The same for a float, with the `f` suffix: "0x1.921fb6p+1f".
std::string hex_literal(float value);

}  // namespace bmds::codegen
