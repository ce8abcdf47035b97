#include "bmds/model/atomic_write.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "bmds/model/input_error.hpp"

namespace bmds::model {
namespace {

namespace fs = std::filesystem;

std::string directory_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// The mode a new file gets from open(2): 0666 less the umask (mkstemp creates 0600).
mode_t new_file_mode() {
  const mode_t mask = ::umask(0);
  ::umask(mask);
  return static_cast<mode_t>(0666 & ~mask);
}

void write_all(int fd, const std::string& content, const std::string& path) {
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw InputError(path, 0, "", std::string("write failed: ") + std::strerror(errno));
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string name = fs::path(path).filename().string();
  std::string temp = (fs::path(directory_of(path)) / ("." + name + ".XXXXXX")).string();
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    throw InputError(
        path, 0, "",
        "cannot create a temporary file in " + directory_of(path) + ": " + std::strerror(errno));
  }
  bool open = true;
  try {
    if (::fchmod(fd, new_file_mode()) != 0) {
      throw InputError(path, 0, "",
                       std::string("cannot set the file mode: ") + std::strerror(errno));
    }
    write_all(fd, content, path);
    if (::fsync(fd) != 0) {
      throw InputError(path, 0, "", std::string("cannot flush to disk: ") + std::strerror(errno));
    }
    open = false;
    if (::close(fd) != 0) {
      throw InputError(path, 0, "", std::string("write failed: ") + std::strerror(errno));
    }
  } catch (...) {
    if (open) ::close(fd);
    ::unlink(temp.c_str());
    throw;
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp.c_str());
    throw InputError(path, 0, "", "cannot rename the temporary file: " + reason);
  }
}

void check_output_path(const std::string& output, const std::vector<std::string>& inputs) {
  const auto refuse = [&](const std::string& problem) {
    throw InputError(output, 0, "", "cannot be the output: " + problem);
  };
  if (output.empty()) refuse("an empty path");
  std::error_code ec;
  if (fs::is_directory(output, ec)) refuse("is a directory");
  const std::string dir = directory_of(output);
  if (!fs::is_directory(dir, ec)) refuse("its directory " + dir + " does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    refuse("its directory " + dir + " is not writable (" + std::strerror(errno) + ")");
  }
  for (const std::string& input : inputs) {
    if (fs::exists(output, ec) && fs::equivalent(output, input, ec)) {
      refuse("it is the input " + input + ", which it would replace");
    }
  }
}

}  // namespace bmds::model
