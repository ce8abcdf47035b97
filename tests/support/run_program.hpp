// Runs a program as a user would, with its memory and CPU time bounded (setrlimit), and
// captures its exit code and output: hostile-input tests need a runaway to fail the test, not
// the machine.
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

namespace bmds::test {

struct ProgramLimits {
  std::uint64_t address_space_bytes = std::uint64_t{1} << 30;  ///< RLIMIT_AS (not under ASan)
  int cpu_seconds = 30;                                        ///< RLIMIT_CPU: a hang ends
};

struct ProgramResult {
  int exit_code = -1;  ///< -1 when killed by a signal
  int signal = 0;
  std::string out, err;
};

/// Whether this build runs under AddressSanitizer (it reserves terabytes of address space, so
/// RLIMIT_AS cannot apply; the CPU limit still does).
inline bool under_asan() {
#if defined(__SANITIZE_ADDRESS__)
  return true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  return true;
#else
  return false;
#endif
#else
  return false;
#endif
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// Runs argv[0] with argv, stdin from /dev/null, within `limits`; `in_child` runs in the
/// child just before exec (same pid as the program).
inline ProgramResult run_program(const std::vector<std::string>& argv,
                                 const ProgramLimits& limits = {},
                                 const std::function<void()>& in_child = {}) {
  char out_name[] = "/tmp/bmds_run_out_XXXXXX";
  char err_name[] = "/tmp/bmds_run_err_XXXXXX";
  const int out_fd = ::mkstemp(out_name);
  const int err_fd = ::mkstemp(err_name);
  ProgramResult result;
  if (out_fd < 0 || err_fd < 0) {
    result.err = "run_program: cannot create the capture files";
    return result;
  }
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null_fd = ::open("/dev/null", O_RDONLY);
    ::dup2(null_fd, 0);
    ::dup2(out_fd, 1);
    ::dup2(err_fd, 2);
    if (!under_asan()) {
      const rlimit as{limits.address_space_bytes, limits.address_space_bytes};
      ::setrlimit(RLIMIT_AS, &as);
    }
    const rlimit cpu{static_cast<rlim_t>(limits.cpu_seconds),
                     static_cast<rlim_t>(limits.cpu_seconds)};
    ::setrlimit(RLIMIT_CPU, &cpu);
    if (in_child) in_child();
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ::close(out_fd);
  ::close(err_fd);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  result.out = slurp(out_name);
  result.err = slurp(err_name);
  ::unlink(out_name);
  ::unlink(err_name);
  return result;
}

}  // namespace bmds::test
