// The one error type for bad input: it names the file, the line (or 0) and the field.
#pragma once

#include <stdexcept>
#include <string>

namespace bmds::model {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, std::string field, const std::string& problem)
      : std::runtime_error(format(file, line, field, problem)),
        file_(std::move(file)),
        line_(line),
        field_(std::move(field)) {}

  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 when the input has no lines (e.g. .mat)
  const std::string& field() const { return field_; }

 private:
  static std::string format(const std::string& file, int line, const std::string& field,
                            const std::string& problem) {
    std::string where = file;
    if (line > 0) where += ":" + std::to_string(line);
    if (!field.empty()) where += ": field '" + field + "'";
    return where + ": " + problem;
  }

  std::string file_;
  int line_;
  std::string field_;
};

}  // namespace bmds::model
