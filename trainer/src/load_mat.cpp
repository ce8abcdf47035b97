// LASA-style MATLAB files: `demos` (cell array of structs, or a struct array) with `pos`,
// `vel`, `t`, `dt` per demo and a file-level `dt` fallback. The file is parsed by mat5.cpp,
// which has checked every size against its bytes; this maps the arrays to demonstrations.
#include <cmath>
#include <string>
#include <vector>

#include "bmds/model/input_error.hpp"
#include "bmds/model/read_file.hpp"
#include "bmds/trainer/input_limits.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "demo_values.hpp"
#include "mat5.hpp"

namespace bmds::trainer {
namespace {

using mat5::Array;
using mat5::ArrayClass;

std::string shape_text(const Array& a) {
  if (a.dims.empty()) return "0x0";
  std::string out;
  for (const std::uint64_t d : a.dims) out += (out.empty() ? "" : "x") + std::to_string(d);
  return out;
}

// Reads the demos of one file; every failure names the file and the MATLAB-style field.
class MatReader {
 public:
  MatReader(const mat5::File& file, std::string path) : file_(file), path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw model::InputError(path_, 0, field, problem);
  }

  // A real, non-complex 2-D double matrix, as d x S (MATLAB and Eigen are both column-major).
  // Checked in size before it is converted: `max_rows` x `max_cols`.
  Eigen::MatrixXd real_matrix(const Array& a, const std::string& field, std::uint64_t max_rows,
                              std::uint64_t max_cols) {
    if (a.array_class == ArrayClass::kEmpty) fail(field, "empty (an array of 0 bytes)");
    if (a.array_class != ArrayClass::kDouble || a.is_logical) {
      fail(field, "expected a real double matrix, found MATLAB class " +
                      std::string(a.is_logical ? "logical" : mat5::class_name(a.array_class)));
    }
    if (a.is_complex) fail(field, "expected real data, found complex numbers");
    if (a.dims.size() != 2) {
      fail(field, "expected a 2-D matrix, found rank " + std::to_string(a.dims.size()));
    }
    if (a.dims[0] > max_rows || a.dims[1] > max_cols) {
      fail(field, shape_text(a) + " is larger than the limit " + std::to_string(max_rows) + "x" +
                      std::to_string(max_cols));
    }
    values_ += static_cast<long>(a.count());
    if (values_ > kMaxValues) {
      fail(field, "the file holds more than " + std::to_string(kMaxValues) +
                      " numbers in its demos (the limit)");
    }
    const std::vector<double> data = a.real();
    const auto rows = static_cast<Eigen::Index>(a.dims[0]);
    const auto cols = static_cast<Eigen::Index>(a.dims[1]);
    Eigen::MatrixXd out(rows, cols);
    if (rows * cols > 0) out = Eigen::Map<const Eigen::MatrixXd>(data.data(), rows, cols);
    for (Eigen::Index c = 0; c < cols; ++c) {
      for (Eigen::Index r = 0; r < rows; ++r) {
        const double x = out(r, c);
        const std::string at =
            " at row " + std::to_string(r + 1) + ", column (sample) " + std::to_string(c + 1);
        if (!std::isfinite(x)) fail(field, (std::isnan(x) ? "NaN" : "Inf") + at);
        if (const auto problem = value_problem(x)) fail(field, *problem + at);
      }
    }
    return out;
  }

  double time_step(const Array& a, const std::string& field) {
    if (a.array_class == ArrayClass::kDouble && a.count() != 1) {
      fail(field, "expected a scalar, found " + shape_text(a));
    }
    const Eigen::MatrixXd m = real_matrix(a, field, 1, 1);
    if (const auto problem = dt_problem(m(0, 0))) fail(field, *problem);
    return m(0, 0);
  }

  Demonstration demo(const Array& demos, bool is_cell, std::uint64_t index) {
    const std::string name = is_cell ? "demos{" + std::to_string(index + 1) + "}"
                                     : "demos(" + std::to_string(index + 1) + ")";
    const Array* holder = &demos;
    std::uint64_t element = index;
    if (is_cell) {
      holder = &demos.children[static_cast<std::size_t>(index)];
      if (holder->array_class == ArrayClass::kEmpty) fail(name, "empty (an array of 0 bytes)");
      if (holder->array_class != ArrayClass::kStruct) {
        fail(name, "expected a struct with 'pos', found MATLAB class " +
                       mat5::class_name(holder->array_class));
      }
      if (holder->count() != 1) fail(name, "expected a 1x1 struct, found " + shape_text(*holder));
      element = 0;
    }
    auto field = [&](const char* key) { return holder->field(element, key); };

    Demonstration out;
    out.source = path_ + ": " + name;
    const Array* pos = field("pos");
    if (pos == nullptr) fail(name + ".pos", "missing (each demo needs 'pos', d x S)");
    if (pos->dims.size() == 2 && pos->dims[0] > static_cast<std::uint64_t>(kMaxInputDim)) {
      fail(name + ".pos", "dimension d = " + std::to_string(pos->dims[0]) +
                              " (rows) is above the maximum " + std::to_string(kMaxInputDim) +
                              "; pos must be d x S");
    }
    out.pos = real_matrix(*pos, name + ".pos", kMaxInputDim, kMaxSamplesPerDemo);
    const Eigen::Index d = out.pos.rows();
    const Eigen::Index samples = out.pos.cols();
    if (d < 1) fail(name + ".pos", "empty (" + shape_text(*pos) + ")");
    if (samples < 3) {
      fail(name + ".pos",
           "only " + std::to_string(samples) + " sample(s) (columns); at least 3 are needed");
    }
    const auto rows = static_cast<std::uint64_t>(d), cols = static_cast<std::uint64_t>(samples);

    // LASA's vel is the forward difference with vel(:, S) = 0 (padding): kept as is, the
    // trainer's preprocessing replaces that padding.
    if (const Array* vel = field("vel")) {
      if (vel->dims != pos->dims) {
        fail(name + ".vel",
             "shape " + shape_text(*vel) + " differs from pos's " + shape_text(*pos));
      }
      out.vel = real_matrix(*vel, name + ".vel", rows, cols);
    }

    if (const Array* t = field("t")) {
      if (t->count() != cols || t->dims.size() != 2 || (t->dims[0] != 1 && t->dims[1] != 1)) {
        fail(name + ".t", "expected a vector of " + std::to_string(samples) +
                              " time stamps (one per column of pos), found " + shape_text(*t));
      }
      const Eigen::MatrixXd time = real_matrix(*t, name + ".t", cols, cols);
      out.time = Eigen::Map<const Eigen::VectorXd>(time.data(), samples);
      for (Eigen::Index i = 1; i < samples; ++i) {
        if (const auto problem = time_step_problem(out.time[i - 1], out.time[i])) {
          fail(name + ".t", "at sample " + std::to_string(i + 1) + ": " + *problem);
        }
      }
    } else {
      double dt = 0.0;
      if (const Array* demo_dt = field("dt")) {
        dt = time_step(*demo_dt, name + ".dt");
      } else if (const Array* file_dt = file_.find("dt")) {
        dt = time_step(*file_dt, "dt");  // checked only where it is used
      } else {
        fail(name + ".t", "no time: the demo has neither 't' nor 'dt', and the file has no 'dt'");
      }
      out.time.resize(samples);
      for (Eigen::Index i = 0; i < samples; ++i) out.time[i] = static_cast<double>(i) * dt;
    }
    return out;
  }

  Demonstrations read() {
    const Array* demos = file_.find("demos");
    if (demos == nullptr) {
      std::string found;
      for (const Array& v : file_.variables) found += (found.empty() ? "" : ", ") + v.name;
      fail("demos", "missing: the file has no variable 'demos' (it holds: " +
                        (found.empty() ? std::string("nothing") : found) + ")");
    }
    const bool is_cell = demos->array_class == ArrayClass::kCell;
    if (!is_cell && demos->array_class != ArrayClass::kStruct) {
      fail("demos", "expected a cell array of structs (or a struct array), found MATLAB class " +
                        mat5::class_name(demos->array_class));
    }
    const std::uint64_t count = demos->count();
    if (count == 0) fail("demos", "empty (" + shape_text(*demos) + "): no demonstrations");
    if (count > static_cast<std::uint64_t>(kMaxDemos)) {
      fail("demos", std::to_string(count) + " demonstrations, above the limit of " +
                        std::to_string(kMaxDemos));
    }
    Demonstrations out;
    out.reserve(static_cast<std::size_t>(count));
    for (std::uint64_t i = 0; i < count; ++i) out.push_back(demo(*demos, is_cell, i));
    return out;
  }

 private:
  const mat5::File& file_;
  std::string path_;
  long values_ = 0;  ///< numbers converted so far
};

}  // namespace

Demonstrations parse_mat(std::string_view bytes, const std::string& name) {
  const mat5::File file = mat5::parse(bytes, name);
  return MatReader(file, name).read();
}

Demonstrations load_mat(const std::string& path) {
  const std::string bytes = model::read_file(path, kMaxInputFileBytes);
  return parse_mat(bytes, path);
}

}  // namespace bmds::trainer
