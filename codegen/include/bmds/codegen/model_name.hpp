// Which names a model's namespace can take: the generated header opens `namespace NAME` at
// global scope, after the standard and runtime headers, in a user's translation unit.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace bmds::codegen {

/// Why `name` cannot name the model's namespace, or nullopt: it must be an ASCII identifier of
/// at most 64 characters, without a leading underscore or "__" (reserved), no C++ keyword, and
/// no name that the C or C++ standard headers or the runtime headers declare at global scope
/// or define as a macro (exp, errno, NULL, FILE, linux, ...: codegen/reserved_names/).
std::optional<std::string> model_name_problem(std::string_view name);

/// model_name_problem(name) is nullopt.
bool is_valid_model_name(const std::string& name);

}  // namespace bmds::codegen
