// Where the tests find the LASA Handwriting Dataset: $BMDS_LASA_DIR, else the default that
// tests/CMakeLists.txt passes (../shared/lasa next to the checkout). Empty when absent.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace bmds::test {

inline std::string lasa_mat_dir() {
  std::string root;
  if (const char* env = std::getenv("BMDS_LASA_DIR"); env != nullptr && *env != '\0') {
    root = env;
  } else if (const char* def = std::getenv("BMDS_LASA_DIR_DEFAULT"); def != nullptr) {
    root = def;
  }
  if (root.empty()) return {};
  const std::filesystem::path mat = std::filesystem::path(root) / "mat";
  return std::filesystem::is_directory(mat) ? mat.string() : std::string();
}

}  // namespace bmds::test
