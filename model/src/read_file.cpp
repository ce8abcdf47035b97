#include "bmds/model/read_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "bmds/model/input_error.hpp"

namespace bmds::model {
namespace {

std::string limit_text(std::size_t bytes) {
  return bytes % (1 << 20) == 0 ? std::to_string(bytes >> 20) + " MiB"
                                : std::to_string(bytes) + " bytes";
}

}  // namespace

std::string read_file(const std::string& path, std::size_t max_bytes) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path, 0, "", std::string("cannot open: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0) {
    throw InputError(path, 0, "", std::string("cannot read: ") + std::strerror(errno));
  }
  if (S_ISDIR(info.st_mode)) throw InputError(path, 0, "", "cannot read: is a directory");
  const auto too_large = [&] {
    return InputError(path, 0, "", "larger than the limit of " + limit_text(max_bytes));
  };
  const bool regular = S_ISREG(info.st_mode);
  if (regular && static_cast<unsigned long long>(info.st_size) > max_bytes) throw too_large();
  std::string bytes;
  bytes.resize(regular ? static_cast<std::size_t>(info.st_size) + 1 : std::size_t{1} << 16);
  std::size_t size = 0;
  while (true) {
    if (size == bytes.size()) {
      if (size > max_bytes) throw too_large();
      bytes.resize(std::min(2 * bytes.size(), max_bytes + 1));
    }
    const ssize_t got = ::read(fd, bytes.data() + size, bytes.size() - size);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path, 0, "", std::string("read error: ") + std::strerror(errno));
    if (got == 0) break;
    size += static_cast<std::size_t>(got);
  }
  if (size > max_bytes) throw too_large();
  bytes.resize(size);
  return bytes;
}

}  // namespace bmds::model
