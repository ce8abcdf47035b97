// Text from an input file made safe and short for a message.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace bmds::model {

/// `text` in single quotes for a message: control characters and bytes outside printable
/// ASCII escaped (\n, \r, \t, \0, \xNN), and cut after `max_chars` characters with the full
/// length said, e.g. 'abcdefgh...' (10485760 bytes).
std::string printable(std::string_view text, std::size_t max_chars = 40);

}  // namespace bmds::model
