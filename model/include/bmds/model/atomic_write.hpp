// Writing an output file so that it is either complete or absent, and never written through
// a name someone else planted: a temporary file of our own, then rename(2).
#pragma once

#include <string>
#include <vector>

namespace bmds::model {

/// Writes `content` to `path`: into a new temporary file in path's directory (mkstemp:
/// O_CREAT | O_EXCL, an unpredictable name, so a symlink or file planted there is never
/// followed or reused), flushed to disk, then renamed over `path` (an existing `path` is
/// replaced, also when it is a symlink: its target is untouched). Throws InputError
/// naming the path on failure, leaving no partial file behind.
void write_file_atomically(const std::string& path, const std::string& content);

/// Before any work: `output` can be written (its directory exists and is writable; it is not
/// a directory) and is none of `inputs` (the same file under any name: the output would
/// replace it). Throws InputError naming the output.
void check_output_path(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace bmds::model
