// CSV demonstrations (format: docs/input-formats.md): a header of x1..xd, optional v1..vd,
// t and demo columns; `#` comment lines; rows of one demo contiguous. The file is read whole,
// up to its size limit; every other limit is checked on the line that would exceed it.
#include <charconv>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "bmds/model/input_error.hpp"
#include "bmds/model/printable.hpp"
#include "bmds/model/read_file.hpp"
#include "bmds/trainer/input_limits.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "demo_values.hpp"

namespace bmds::trainer {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

std::vector<std::string_view> split_fields(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      out.push_back(trim(line.substr(start)));
      return out;
    }
    out.push_back(trim(line.substr(start, comma - start)));
    start = comma + 1;
  }
}

// A decimal number, the whole field (locale-independent; "+1.5", "1e-3", "nan", "inf" parse).
// `out_of_range` (optional) tells a well-formed number beyond the range of double apart.
std::optional<double> parse_number(std::string_view text, bool* out_of_range = nullptr) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') {
    text.remove_prefix(1);
  }
  double value = 0.0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (out_of_range != nullptr) *out_of_range = ec == std::errc::result_out_of_range && ptr == end;
  if (ec != std::errc() || ptr != end || text.empty()) return std::nullopt;
  return value;
}

// "x7" -> 7 for prefix 'x'; nullopt when the name is not that prefix and a positive integer.
// Large indices are returned as they are (the caller refuses them by the dimension limit).
std::optional<int> indexed_column(std::string_view name, char prefix) {
  if (name.size() < 2 || name.front() != prefix || name[1] == '0') return std::nullopt;
  int value = 0;
  const char* end = name.data() + name.size();
  const auto [ptr, ec] = std::from_chars(name.data() + 1, end, value);
  if (ec != std::errc() || ptr != end || value < 1) return std::nullopt;
  return value;
}

struct Layout {
  int dim = 0;
  std::vector<int> x_col, v_col;  ///< field index of x1..xd, v1..vd (v empty when absent)
  int t_col = -1;
  int demo_col = -1;
  std::vector<std::string> names;  ///< column names, by field index
};

struct DemoRows {
  std::string name;  ///< the `demo` value ("" without a demo column)
  int first_line = 0, last_line = 0;
  std::vector<double> pos, vel, time;  ///< pos/vel row-major per sample: d values per row
};

class CsvReader {
 public:
  CsvReader(std::string path, const LoadOptions& options)
      : path_(std::move(path)), options_(options) {}

  [[noreturn]] void fail(int line, const std::string& column, const std::string& problem) const {
    throw model::InputError(path_, line, column, problem);
  }

  Demonstrations read() { return parse(model::read_file(path_, kMaxInputFileBytes)); }

  Demonstrations parse(std::string_view text) {
    if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // a UTF-8 byte order mark
    int line_no = 0;
    bool any_content = false;
    bool have_header = false;
    Layout layout;
    std::vector<DemoRows> demos;
    std::map<std::string, std::size_t> demo_index;  // demo name -> position in `demos`
    while (!text.empty()) {
      ++line_no;
      const std::string_view line = next_line(text, line_no);
      const std::string_view trimmed = trim(line);
      if (trimmed.empty()) continue;
      any_content = true;
      if (trimmed.front() == '#') continue;
      if (!have_header) {
        layout = header(trimmed, line_no);
        have_header = true;
        continue;
      }
      row(trimmed, line_no, layout, demos, demo_index);
    }
    if (!any_content) fail(0, "", "empty file: expected a header line such as 'x1,x2'");
    if (!have_header) fail(line_no, "", "missing header: the file holds only comments");
    if (demos.empty()) {
      fail(header_line_, "", "no data rows after the header (at least 3 samples are needed)");
    }
    return finish(layout, demos);
  }

 private:
  // Cuts the first line (ended by LF, CRLF or a lone CR) off `text`.
  std::string_view next_line(std::string_view& text, int line_no) const {
    const std::size_t end = text.find_first_of("\r\n");
    const std::size_t length = end == std::string_view::npos ? text.size() : end;
    if (length > kMaxLineBytes) {
      fail(line_no, "",
           "line longer than the limit of " + std::to_string(kMaxLineBytes) +
               " bytes: " + model::printable(text.substr(0, length)));
    }
    const std::string_view line = text.substr(0, length);
    std::size_t skip = length;
    if (skip < text.size()) skip += text.compare(skip, 2, "\r\n") == 0 ? 2 : 1;
    text.remove_prefix(skip);
    return line;
  }

  Layout header(std::string_view text, int line_no) {
    header_line_ = line_no;
    const auto fields = split_fields(text);
    bool all_numbers = true;
    for (const auto f : fields) all_numbers = all_numbers && parse_number(f).has_value();
    if (all_numbers) {
      fail(line_no, "",
           "missing header: the first non-comment line must name the columns (x1,...,xd and "
           "optionally v1,...,vd, t, demo), found data");
    }
    Layout layout;
    std::map<int, int> xs, vs;  // index -> field
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string name(fields[i]);
      const int field = static_cast<int>(i);
      for (const auto& seen : layout.names) {
        if (seen == name) fail(line_no, name, "duplicate column");
      }
      layout.names.push_back(name);
      if (name.empty())
        fail(line_no, "", "empty column name (field " + std::to_string(i + 1) + ")");
      if (name == "t") {
        layout.t_col = field;
      } else if (name == "demo") {
        layout.demo_col = field;
      } else if (const auto k = indexed_column(name, 'x')) {
        xs[*k] = field;
      } else if (const auto kv = indexed_column(name, 'v')) {
        vs[*kv] = field;
      } else {
        fail(line_no, name,
             "unknown column (expected x1..xd, v1..vd, t or demo; names are case-sensitive)");
      }
    }
    if (xs.empty()) fail(line_no, "x1", "missing: at least the position column x1 is required");
    const int dim = xs.rbegin()->first;
    if (dim > kMaxInputDim) {
      fail(line_no, "x" + std::to_string(dim),
           "dimension d = " + std::to_string(dim) + " is above the maximum " +
               std::to_string(kMaxInputDim));
    }
    for (int k = 1; k <= dim; ++k) {
      if (xs.count(k) == 0) {
        fail(line_no, "x" + std::to_string(k),
             "missing: position columns must be x1..xd without gaps (found x" +
                 std::to_string(dim) + ")");
      }
    }
    if (!vs.empty()) {
      for (int k = 1; k <= dim; ++k) {
        if (vs.count(k) == 0) {
          fail(line_no, "v" + std::to_string(k),
               "missing: velocity columns must be all of v1..v" + std::to_string(dim) + " or none");
        }
      }
      if (vs.rbegin()->first > dim) {
        fail(line_no, "v" + std::to_string(vs.rbegin()->first),
             "velocity column without a position column (d = " + std::to_string(dim) + ")");
      }
    }
    if (layout.t_col < 0) {
      if (!options_.dt) {
        fail(line_no, "t",
             "missing: no time column 't' and no sample period given (bmds train --dt)");
      }
      if (const auto problem = dt_problem(*options_.dt)) fail(0, "dt", *problem);
    }
    layout.dim = dim;
    for (int k = 1; k <= dim; ++k) layout.x_col.push_back(xs[k]);
    for (int k = 1; k <= dim && !vs.empty(); ++k) layout.v_col.push_back(vs[k]);
    return layout;
  }

  double value(std::string_view field, int line_no, const std::string& column) const {
    bool out_of_range = false;
    const auto parsed = parse_number(field, &out_of_range);
    if (out_of_range) {
      fail(line_no, column, "number out of the range of double: " + model::printable(field));
    }
    if (!parsed) fail(line_no, column, "not a number: " + model::printable(field));
    if (const auto problem = value_problem(*parsed)) fail(line_no, column, *problem);
    return *parsed;
  }

  void row(std::string_view text, int line_no, const Layout& layout, std::vector<DemoRows>& demos,
           std::map<std::string, std::size_t>& demo_index) {
    const auto fields = split_fields(text);
    if (fields.size() != layout.names.size()) {
      fail(line_no, "",
           "expected " + std::to_string(layout.names.size()) +
               " fields (as in the header on line " + std::to_string(header_line_) + "), found " +
               std::to_string(fields.size()));
    }
    std::string name;
    if (layout.demo_col >= 0) {
      name = std::string(fields[static_cast<std::size_t>(layout.demo_col)]);
      if (name.empty()) fail(line_no, "demo", "empty demo name");
    }
    const auto found = demo_index.find(name);
    if (found == demo_index.end()) {
      if (demos.size() >= static_cast<std::size_t>(kMaxDemos)) {
        fail(line_no, "demo",
             "demo " + model::printable(name) + " would be demo " + std::to_string(kMaxDemos + 1) +
                 ", above the limit of " + std::to_string(kMaxDemos));
      }
      demo_index.emplace(name, demos.size());
      demos.push_back(DemoRows{name, line_no, line_no, {}, {}, {}});
    } else if (found->second + 1 != demos.size()) {
      const DemoRows& earlier = demos[found->second];
      fail(line_no, "demo",
           "rows of demo " + model::printable(name) + " are not contiguous: it ran on lines " +
               std::to_string(earlier.first_line) + "-" + std::to_string(earlier.last_line) +
               ", then demo " + model::printable(demos.back().name) + " began");
    }
    DemoRows& demo = demos.back();
    demo.last_line = line_no;
    if (static_cast<long>(demo.pos.size()) / layout.dim >= kMaxSamplesPerDemo) {
      fail(
          line_no, layout.demo_col >= 0 ? "demo" : "",
          "more than " + std::to_string(kMaxSamplesPerDemo) + " samples in " +
              (name.empty() ? std::string("the demonstration") : "demo " + model::printable(name)) +
              " (the limit)");
    }
    values_ += layout.dim * (layout.v_col.empty() ? 1 : 2) + (layout.t_col >= 0 ? 1 : 0);
    if (values_ > kMaxValues) {
      fail(line_no, "",
           "more than " + std::to_string(kMaxValues) + " numbers in the file (the limit)");
    }
    for (int k = 0; k < layout.dim; ++k) {
      const int c = layout.x_col[static_cast<std::size_t>(k)];
      demo.pos.push_back(value(fields[static_cast<std::size_t>(c)], line_no,
                               layout.names[static_cast<std::size_t>(c)]));
    }
    for (std::size_t k = 0; k < layout.v_col.size(); ++k) {
      const int c = layout.v_col[k];
      demo.vel.push_back(value(fields[static_cast<std::size_t>(c)], line_no,
                               layout.names[static_cast<std::size_t>(c)]));
    }
    if (layout.t_col >= 0) {
      const double t = value(fields[static_cast<std::size_t>(layout.t_col)], line_no, "t");
      if (!demo.time.empty()) {
        if (const auto problem = time_step_problem(demo.time.back(), t)) {
          fail(
              line_no, "t",
              *problem + (name.empty() ? std::string() : " (demo " + model::printable(name) + ")"));
        }
      }
      demo.time.push_back(t);
    }
  }

  Demonstrations finish(const Layout& layout, const std::vector<DemoRows>& demos) const {
    Demonstrations out;
    out.reserve(demos.size());
    const Eigen::Index d = layout.dim;
    for (const DemoRows& rows : demos) {
      const auto samples = static_cast<Eigen::Index>(rows.pos.size()) / d;
      const std::string which = rows.name.empty() ? "" : "demo " + model::printable(rows.name);
      if (samples < 3) {
        fail(rows.first_line, layout.demo_col >= 0 ? "demo" : "",
             (which.empty() ? std::string("the demonstration") : which) + " has only " +
                 std::to_string(samples) + " sample(s) (lines " + std::to_string(rows.first_line) +
                 "-" + std::to_string(rows.last_line) + "); at least 3 are needed");
      }
      Demonstration demo;
      demo.source = which.empty()
                        ? path_
                        : path_ + ": " + which + " (lines " + std::to_string(rows.first_line) +
                              "-" + std::to_string(rows.last_line) + ")";
      // Stored one sample per row, i.e. d x S column-major.
      demo.pos = Eigen::Map<const Eigen::MatrixXd>(rows.pos.data(), d, samples);
      if (!rows.vel.empty())
        demo.vel = Eigen::Map<const Eigen::MatrixXd>(rows.vel.data(), d, samples);
      if (layout.t_col >= 0) {
        demo.time = Eigen::Map<const Eigen::VectorXd>(rows.time.data(), samples);
      } else {
        demo.time.resize(samples);
        for (Eigen::Index i = 0; i < samples; ++i)
          demo.time[i] = static_cast<double>(i) * *options_.dt;
      }
      out.push_back(std::move(demo));
    }
    return out;
  }

  std::string path_;
  const LoadOptions& options_;
  int header_line_ = 0;
  long values_ = 0;  ///< numbers read so far
};

}  // namespace

Demonstrations load_csv(const std::string& path, const LoadOptions& options) {
  return CsvReader(path, options).read();
}

Demonstrations parse_csv(std::string_view text, const std::string& name,
                         const LoadOptions& options) {
  return CsvReader(name, options).parse(text);
}

}  // namespace bmds::trainer
