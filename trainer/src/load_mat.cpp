// LASA-style MATLAB files read with libmatio: `demos` (cell array of structs, or a struct
// array) with `pos`, `vel`, `t`, `dt` per demo and a file-level `dt` fallback.
#include <matio.h>

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bmds/model/input_error.hpp"
#include "bmds/trainer/load_demonstrations.hpp"

namespace bmds::trainer {
namespace {

struct MatCloser {
  void operator()(mat_t* mat) const { Mat_Close(mat); }
};
struct VarFreer {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

// matio reports problems through a global log hook (stderr by default). Keep the last message
// so that it can go into our error, and keep stderr clean.
thread_local std::string matio_last_message;

void capture_matio_log(int /*log_level*/, char* message) {
  matio_last_message = message != nullptr ? message : "";
}

std::string matio_detail() {
  if (matio_last_message.empty()) return "";
  return " (libmatio: " + matio_last_message + ")";
}

std::string shape_text(const matvar_t& var) {
  std::string out;
  for (int i = 0; i < var.rank; ++i) {
    if (i > 0) out += "x";
    out += std::to_string(var.dims[i]);
  }
  return out.empty() ? "0x0" : out;
}

// Product of the dimensions; SIZE_MAX when it overflows (a damaged file).
std::size_t element_count(const matvar_t& var) {
  if (var.rank <= 0 || var.dims == nullptr) return 0;
  std::size_t n = 1;
  for (int i = 0; i < var.rank; ++i) {
    if (__builtin_mul_overflow(n, var.dims[i], &n)) return SIZE_MAX;
  }
  return n;
}

// Entry i of a cell's or struct array's table of matvar_t pointers. libmatio's own
// accessors (Mat_VarGetCell, Mat_VarGetStructFieldByName) do not check the table and crash
// on some damaged files (found by mutating LASA files); this checks it first.
matvar_t* pointer_entry(const matvar_t& var, std::size_t i) {
  if (var.data == nullptr || var.data_size != static_cast<int>(sizeof(matvar_t*))) return nullptr;
  if (var.nbytes / sizeof(matvar_t*) <= i) return nullptr;
  return static_cast<matvar_t* const*>(var.data)[i];
}

// Field `name` of element `index` of a struct array, or nullptr.
matvar_t* struct_field(const matvar_t& var, const char* name, std::size_t index) {
  if (var.class_type != MAT_C_STRUCT) return nullptr;
  const unsigned count = Mat_VarGetNumberOfFields(const_cast<matvar_t*>(&var));
  char* const* names = Mat_VarGetStructFieldnames(&var);
  if (names == nullptr) return nullptr;
  for (unsigned f = 0; f < count; ++f) {
    if (names[f] != nullptr && std::strcmp(names[f], name) == 0) {
      return pointer_entry(var, index * count + f);
    }
  }
  return nullptr;
}

// A truncated MAT 5 file is not always noticed by libmatio (a cut inside a field's data can
// come back as a complete-looking variable), so check that every top-level data element
// fits in the file: 128-byte header, then elements of an 8-byte tag (type, byte count) and data.
std::optional<std::string> mat5_truncation(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (file == nullptr) return std::nullopt;
  std::error_code ec;
  const auto size = static_cast<std::uint64_t>(std::filesystem::file_size(path, ec));
  unsigned char header[128];
  std::optional<std::string> problem;
  if (!ec && std::fread(header, 1, sizeof header, file) == sizeof header) {
    const bool little = header[126] == 'I' && header[127] == 'M';  // written as uint16 'MI'
    auto u32 = [little](const unsigned char* b) {
      return little ? (std::uint32_t{b[3]} << 24) | (std::uint32_t{b[2]} << 16) |
                          (std::uint32_t{b[1]} << 8) | std::uint32_t{b[0]}
                    : (std::uint32_t{b[0]} << 24) | (std::uint32_t{b[1]} << 16) |
                          (std::uint32_t{b[2]} << 8) | std::uint32_t{b[3]};
    };
    std::uint64_t offset = 128;
    unsigned char tag[8];
    while (offset + 8 <= size && !problem) {
      if (std::fseek(file, static_cast<long>(offset), SEEK_SET) != 0 ||
          std::fread(tag, 1, sizeof tag, file) != sizeof tag) {
        problem = "cannot read the data element at byte " + std::to_string(offset);
        break;
      }
      const std::uint32_t type = u32(tag);
      std::uint64_t bytes = u32(tag + 4);
      if (type != 15) bytes = (bytes + 7) / 8 * 8;  // uncompressed elements are 8-byte aligned
      if (offset + 8 + bytes > size) {
        problem = "truncated: the data element at byte " + std::to_string(offset) + " needs " +
                  std::to_string(bytes) + " bytes, the file has " +
                  std::to_string(size - offset - 8) + " left";
      }
      offset += 8 + bytes;
    }
    if (!problem && offset < size) {
      problem = "truncated: " + std::to_string(size - offset) + " byte(s) at byte " +
                std::to_string(offset) + " are not a complete data element";
    }
  }
  std::fclose(file);
  return problem;
}

// Reads the demos of one file; every failure names the file and the MATLAB-style field.
class MatReader {
 public:
  explicit MatReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& problem) const {
    throw model::InputError(path_, 0, field, problem);
  }

  // A real, non-complex 2-D double matrix, as d x S (MATLAB and Eigen are both column-major).
  Eigen::MatrixXd real_matrix(const matvar_t& var, const std::string& field) const {
    if (var.class_type == MAT_C_EMPTY) fail(field, unreadable());
    if (var.class_type != MAT_C_DOUBLE || var.data_type != MAT_T_DOUBLE || var.isLogical) {
      fail(field,
           "expected a real double matrix, found MATLAB class " + class_name(var.class_type));
    }
    if (var.isComplex) fail(field, "expected real data, found complex numbers");
    if (var.rank != 2) fail(field, "expected a 2-D matrix, found rank " + std::to_string(var.rank));
    const auto rows = static_cast<Eigen::Index>(var.dims[0]);
    const auto cols = static_cast<Eigen::Index>(var.dims[1]);
    const std::size_t count = element_count(var);
    if (count > 0 && (var.data == nullptr || var.data_size != static_cast<int>(sizeof(double)) ||
                      var.nbytes / sizeof(double) < count)) {
      fail(field, "data could not be read" + matio_detail());
    }
    Eigen::MatrixXd out(rows, cols);
    if (rows * cols > 0) {
      out = Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(var.data), rows, cols);
    }
    for (Eigen::Index c = 0; c < cols; ++c) {
      for (Eigen::Index r = 0; r < rows; ++r) {
        if (!std::isfinite(out(r, c))) {
          fail(field, std::string(std::isnan(out(r, c)) ? "NaN" : "Inf") + " at row " +
                          std::to_string(r + 1) + ", column (sample) " + std::to_string(c + 1));
        }
      }
    }
    return out;
  }

  double positive_scalar(const matvar_t& var, const std::string& field) const {
    const Eigen::MatrixXd m = real_matrix(var, field);
    if (m.size() != 1) fail(field, "expected a scalar, found " + shape_text(var));
    if (!(m(0, 0) > 0.0)) fail(field, "time step must be positive, found " + number(m(0, 0)));
    return m(0, 0);
  }

  Demonstration demo(matvar_t& demos, bool is_cell, int index) const {
    const std::string name = is_cell ? "demos{" + std::to_string(index + 1) + "}"
                                     : "demos(" + std::to_string(index + 1) + ")";
    matvar_t* holder = &demos;
    std::size_t field_index = static_cast<std::size_t>(index);
    if (is_cell) {
      holder = pointer_entry(demos, field_index);
      if (holder == nullptr || holder->class_type == MAT_C_EMPTY) fail(name, unreadable());
      if (holder->class_type != MAT_C_STRUCT) {
        fail(name,
             "expected a struct with 'pos', found MATLAB class " + class_name(holder->class_type));
      }
      if (element_count(*holder) != 1) {
        fail(name, "expected a 1x1 struct, found " + shape_text(*holder));
      }
      field_index = 0;
    }
    auto field = [&](const char* key) { return struct_field(*holder, key, field_index); };

    Demonstration out;
    out.source = path_ + ": " + name;
    const matvar_t* pos = field("pos");
    if (pos == nullptr) fail(name + ".pos", "missing (each demo needs 'pos', d x S)");
    out.pos = real_matrix(*pos, name + ".pos");
    const Eigen::Index d = out.pos.rows();
    const Eigen::Index samples = out.pos.cols();
    if (d < 1) fail(name + ".pos", "empty (" + shape_text(*pos) + ")");
    if (d > kMaxInputDim) {
      fail(name + ".pos", "dimension d = " + std::to_string(d) + " (rows) is above the maximum " +
                              std::to_string(kMaxInputDim) + "; pos must be d x S");
    }
    if (samples < 3) {
      fail(name + ".pos",
           "only " + std::to_string(samples) + " sample(s) (columns); at least 3 are needed");
    }

    // LASA's vel is the forward difference with vel(:, S) = 0 (padding): kept as is, the
    // trainer's preprocessing replaces that padding.
    if (const matvar_t* vel = field("vel")) {
      out.vel = real_matrix(*vel, name + ".vel");
      if (out.vel.rows() != d || out.vel.cols() != samples) {
        fail(name + ".vel",
             "shape " + shape_text(*vel) + " differs from pos's " + shape_text(*pos));
      }
    }

    if (const matvar_t* t = field("t")) {
      const Eigen::MatrixXd time = real_matrix(*t, name + ".t");
      if (time.size() != samples || (time.rows() != 1 && time.cols() != 1)) {
        fail(name + ".t", "expected a vector of " + std::to_string(samples) +
                              " time stamps (one per column of pos), found " + shape_text(*t));
      }
      out.time = Eigen::Map<const Eigen::VectorXd>(time.data(), samples);
      for (Eigen::Index i = 1; i < samples; ++i) {
        if (!(out.time[i] > out.time[i - 1])) {
          fail(name + ".t", "time not strictly increasing at sample " + std::to_string(i + 1) +
                                " (" + number(out.time[i - 1]) + " then " + number(out.time[i]) +
                                ")");
        }
      }
    } else {
      double dt = 0.0;
      if (const matvar_t* demo_dt = field("dt")) {
        dt = positive_scalar(*demo_dt, name + ".dt");
      } else if (file_dt_) {
        dt = positive_scalar(*file_dt_, "dt");  // checked only where it is used
      } else {
        fail(name + ".t", "no time: the demo has neither 't' nor 'dt', and the file has no 'dt'");
      }
      out.time.resize(samples);
      for (Eigen::Index i = 0; i < samples; ++i) out.time[i] = static_cast<double>(i) * dt;
    }
    return out;
  }

  Demonstrations read() {
    std::FILE* probe = std::fopen(path_.c_str(), "rb");
    if (probe == nullptr) fail("", std::string("cannot open: ") + std::strerror(errno));
    std::fclose(probe);
    std::error_code ec;
    if (std::filesystem::is_directory(path_, ec)) fail("", "cannot read: is a directory");
    const auto size = std::filesystem::file_size(path_, ec);
    if (!ec && size < 128) {
      fail("", "not a MATLAB MAT file: " + std::to_string(size) +
                   " bytes, shorter than the 128-byte MAT header");
    }

    matio_last_message.clear();
    Mat_LogInitFunc("bmds", capture_matio_log);
    MatFile mat(Mat_Open(path_.c_str(), MAT_ACC_RDONLY));
    if (!mat) fail("", "not a MATLAB MAT file (or an unsupported version)" + matio_detail());
    if (Mat_GetVersion(mat.get()) == MAT_FT_MAT5) {
      if (const auto problem = mat5_truncation(path_)) fail("", *problem);
    }

    std::vector<std::string> names;
    while (MatVar info{Mat_VarReadNextInfo(mat.get())}) {
      if (info->name != nullptr) names.emplace_back(info->name);
    }
    auto has = [&](const std::string& n) {
      for (const auto& x : names) {
        if (x == n) return true;
      }
      return false;
    };

    if (has("dt")) {
      file_dt_.reset(Mat_VarRead(mat.get(), "dt"));
      if (!file_dt_) fail("dt", "could not be read" + matio_detail());
    }
    if (!has("demos")) {
      std::string found;
      for (const auto& n : names) found += (found.empty() ? "" : ", ") + n;
      fail("demos", "missing: the file has no variable 'demos' (it holds: " +
                        (found.empty() ? std::string("nothing readable") : found) + ")");
    }
    MatVar demos(Mat_VarRead(mat.get(), "demos"));
    if (!demos) fail("demos", "could not be read" + matio_detail());
    const bool is_cell = demos->class_type == MAT_C_CELL;
    if (!is_cell && demos->class_type != MAT_C_STRUCT) {
      fail("demos", "expected a cell array of structs (or a struct array), found MATLAB class " +
                        class_name(demos->class_type));
    }
    const std::size_t count = element_count(*demos);
    if (count == 0) fail("demos", "empty (" + shape_text(*demos) + "): no demonstrations");
    const std::size_t fields = is_cell ? 1 : Mat_VarGetNumberOfFields(demos.get());
    if (fields == 0 || count > INT_MAX || pointer_entry(*demos, count * fields - 1) == nullptr) {
      fail("demos", unreadable());
    }
    Demonstrations out;
    out.reserve(count);
    for (std::size_t i = 0; i < count; ++i)
      out.push_back(demo(*demos, is_cell, static_cast<int>(i)));
    return out;
  }

 private:
  // matio marks what it could not read as class "empty" (MATLAB itself stores [] as double).
  static std::string unreadable() {
    return "empty or unreadable (is the file truncated or damaged?)" + matio_detail();
  }

  static std::string number(double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    return buf;
  }

  static std::string class_name(matio_classes c) {
    switch (c) {
      case MAT_C_EMPTY:
        return "empty";
      case MAT_C_CELL:
        return "cell";
      case MAT_C_STRUCT:
        return "struct";
      case MAT_C_OBJECT:
        return "object";
      case MAT_C_CHAR:
        return "char";
      case MAT_C_SPARSE:
        return "sparse";
      case MAT_C_DOUBLE:
        return "double";
      case MAT_C_SINGLE:
        return "single";
      case MAT_C_INT8:
        return "int8";
      case MAT_C_UINT8:
        return "uint8";
      case MAT_C_INT16:
        return "int16";
      case MAT_C_UINT16:
        return "uint16";
      case MAT_C_INT32:
        return "int32";
      case MAT_C_UINT32:
        return "uint32";
      case MAT_C_INT64:
        return "int64";
      case MAT_C_UINT64:
        return "uint64";
      case MAT_C_FUNCTION:
        return "function";
      case MAT_C_OPAQUE:
        return "opaque";
    }
    return "unknown";
  }

  std::string path_;
  MatVar file_dt_;  ///< the file-level `dt`, the time step of demos without `t` and `dt`
};

}  // namespace

Demonstrations load_mat(const std::string& path) {
  return MatReader(path).read();
}

}  // namespace bmds::trainer
