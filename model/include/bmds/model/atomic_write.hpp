// Writing an output file so that it is either complete or absent: temp file, then rename.
#pragma once

#include <string>

namespace bmds::model {

/// Writes `content` to `path` via `path.tmp.<pid>` and rename(2). Throws std::runtime_error
/// naming the path on failure, leaving no partial file behind.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace bmds::model
