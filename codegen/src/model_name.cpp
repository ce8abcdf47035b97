#include "bmds/codegen/model_name.hpp"

#include <algorithm>

#include "reserved_names.hpp"

namespace bmds::codegen {
namespace {

bool is_letter(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

bool in_sorted(const std::string_view* first, std::size_t count, std::string_view name) {
  return std::binary_search(first, first + count, name);
}

}  // namespace

std::optional<std::string> model_name_problem(std::string_view name) {
  if (name.empty()) return "an empty name";
  if (name.size() > 64) return "longer than 64 characters";
  for (const char c : name) {
    if (!(is_letter(c) || is_digit(c) || c == '_')) {
      return "not a C++ identifier (ASCII letters, digits and _ only)";
    }
  }
  if (is_digit(name.front())) return "not a C++ identifier (it starts with a digit)";
  if (name.front() == '_' || name.find("__") != std::string_view::npos) {
    return "reserved for the implementation (a leading _ or a double __)";
  }
  if (in_sorted(kKeywords, kKeywordCount, name)) return "a C++ keyword";
  if (in_sorted(kReservedNames, kReservedNameCount, name)) {
    return "a name the C or C++ standard headers or the runtime declare or define as a macro "
           "(a namespace of that name would not compile, or would reopen theirs)";
  }
  return std::nullopt;
}

bool is_valid_model_name(const std::string& name) {
  return !model_name_problem(name);
}

}  // namespace bmds::codegen
