// What a test does when it needs the LASA Handwriting Dataset. The dataset is found by the one
// rule of evaluation::find_lasa_shape ($BMDS_LASA_DIR, else the default tests/CMakeLists.txt
// passes: ../shared/lasa next to the checkout). When it is absent the test is skipped: it prints
// BMDS_TEST_SKIP_MARKER, which ctest's SKIP_REGULAR_EXPRESSION reports as "Skipped", never as
// passed. Where the environment variable CI is set the dataset is part of the set-up, so its
// absence fails the test instead.
#pragma once

#include <catch2/catch.hpp>
#include <cstdlib>
#include <optional>
#include <string>

#include "bmds/evaluation/lasa.hpp"

#ifndef BMDS_TEST_SKIP_MARKER
#error "tests/CMakeLists.txt defines BMDS_TEST_SKIP_MARKER (the skip text ctest looks for)"
#endif

namespace bmds::test {

/// True where CI is set (to anything but empty): missing data is then a broken set-up.
inline bool running_in_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && *ci != '\0';
}

/// The path of the shape's .mat file; when the dataset or the shape is absent, fails the test
/// under CI and otherwise reports a skip, and returns nullopt (the caller returns).
inline std::optional<std::string> lasa_shape_or_skip(const std::string& shape) {
  if (auto path = evaluation::find_lasa_shape(shape)) return path;
  const char* dir = std::getenv("BMDS_LASA_DIR");
  const std::string where = dir != nullptr && *dir != '\0' ? std::string("BMDS_LASA_DIR=") + dir
                                                           : std::string("the default folder");
  if (running_in_ci()) {
    FAIL("LASA shape " << shape << " not found in " << where
                       << ", and CI is set: the dataset belongs to the CI set-up");
  }
  WARN(BMDS_TEST_SKIP_MARKER << ": LASA shape " << shape << " not found in " << where
                             << " (set BMDS_LASA_DIR to the folder that holds mat/)");
  return std::nullopt;
}

}  // namespace bmds::test
