// Writing demonstrations in the CSV format of docs/input-formats.md (exact round trip).
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "bmds/model/atomic_write.hpp"
#include "bmds/trainer/example_demonstrations.hpp"

namespace bmds::trainer {
namespace {

void append_number(std::string& out, double x) {
  if (!std::isfinite(x)) throw std::invalid_argument("write_demonstrations_csv: non-finite value");
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);  // 17 significant digits round-trip any double
  out += buf;
}

}  // namespace

void write_demonstrations_csv(const Demonstrations& demos, const std::string& path) {
  if (demos.empty()) throw std::invalid_argument(path + ": no demonstrations to write");
  const Eigen::Index d = demos.front().pos.rows();
  bool with_vel = true;
  for (const Demonstration& demo : demos) {
    if (demo.pos.rows() != d || demo.time.size() != demo.pos.cols()) {
      throw std::invalid_argument(path + ": " + demo.source + ": inconsistent shapes");
    }
    if (demo.vel.size() == 0) {
      with_vel = false;
    } else if (demo.vel.rows() != d || demo.vel.cols() != demo.pos.cols()) {
      throw std::invalid_argument(path + ": " + demo.source + ": velocity shape differs");
    }
  }
  std::string out = "# bmds demonstrations: " + std::to_string(demos.size()) +
                    " demos, d = " + std::to_string(d) + " (format: docs/input-formats.md)\n";
  out += "demo,t";
  for (Eigen::Index k = 1; k <= d; ++k) out += ",x" + std::to_string(k);
  for (Eigen::Index k = 1; with_vel && k <= d; ++k) out += ",v" + std::to_string(k);
  out += '\n';
  for (std::size_t n = 0; n < demos.size(); ++n) {
    const Demonstration& demo = demos[n];
    const std::string label = std::to_string(n + 1);
    for (Eigen::Index s = 0; s < demo.pos.cols(); ++s) {
      out += label;
      out += ',';
      append_number(out, demo.time[s]);
      for (Eigen::Index k = 0; k < d; ++k) {
        out += ',';
        append_number(out, demo.pos(k, s));
      }
      for (Eigen::Index k = 0; with_vel && k < d; ++k) {
        out += ',';
        append_number(out, demo.vel(k, s));
      }
      out += '\n';
    }
  }
  model::write_file_atomically(path, out);
}

}  // namespace bmds::trainer
