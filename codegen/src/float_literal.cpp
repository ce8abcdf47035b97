#include "bmds/codegen/float_literal.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace bmds::codegen {

std::string hex_literal(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("NaN or infinity cannot be emitted");
  char buffer[64];
  // %a prints the exact binary value (glibc: normalized 0x1.xxxp+e, subnormals 0x0.xxxp-1022).
  std::snprintf(buffer, sizeof buffer, "%a", value);
  return buffer;
}

std::string hex_literal(float value) {
  if (!std::isfinite(value)) throw std::invalid_argument("NaN or infinity cannot be emitted");
  // Every float is exactly a double, so printing the promoted value loses nothing; the `f`
  // suffix then converts the literal back to the same float without rounding.
  return hex_literal(static_cast<double>(value)) + "f";
}

}  // namespace bmds::codegen
