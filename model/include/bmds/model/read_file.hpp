// Reading a whole input file with a size limit, so that an endless stream (/dev/zero, a FIFO)
// or a huge file stops at the limit instead of filling the memory.
#pragma once

#include <cstddef>
#include <string>

namespace bmds::model {

/// The bytes of `path`. Throws InputError(path, 0, "", ...) when it cannot be opened, is a
/// directory, or holds more than `max_bytes` (regular files are refused from their size,
/// before reading; streams after `max_bytes` + 1 bytes).
std::string read_file(const std::string& path, std::size_t max_bytes);

}  // namespace bmds::model
