// The identifiers of the C and C++ standard headers and of the runtime headers that a model's
// namespace cannot take (codegen/reserved_names/: how they are found, and the list).
#pragma once

#include <cstddef>
#include <string_view>

namespace bmds::codegen {

extern const std::string_view kReservedNames[];  ///< sorted bytewise (LC_ALL=C)
extern const std::size_t kReservedNameCount;
extern const std::string_view kKeywords[];  ///< C++ keywords, alternative tokens, typeof; sorted
extern const std::size_t kKeywordCount;

}  // namespace bmds::codegen
