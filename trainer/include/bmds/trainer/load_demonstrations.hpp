// Reading demonstrations from LASA .mat files and CSV files (docs/input-formats.md).
// Every problem throws InputError naming the file, line and field; nothing is half-loaded.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "bmds/trainer/demonstration.hpp"

namespace bmds::trainer {

struct LoadOptions {
  std::optional<double> dt;         ///< sample period [s] for CSV files without a time column
  double end_tolerance_rel = 0.05;  ///< demos' end points may differ by this fraction of the
                                    ///< bounding-box diagonal (the paper assumes one target)
};

/// A LASA-style MATLAB file: `demos`, a cell array of structs with `pos` (d x S), optional
/// `vel` (d x S), `t` (1 x S) and/or `dt` (scalar; the file-level `dt` is the fallback).
Demonstrations load_mat(const std::string& path);
/// The same from a file's bytes; `name` is used in messages.
Demonstrations parse_mat(std::string_view bytes, const std::string& name);

/// A CSV file: one demonstration, or several told apart by a `demo` column.
Demonstrations load_csv(const std::string& path, const LoadOptions& options);
/// The same from a file's text; `name` is used in messages.
Demonstrations parse_csv(std::string_view text, const std::string& name,
                         const LoadOptions& options);

/// The options themselves: dt (when given) and end_tolerance_rel finite and in range. Throws
/// InputError("options", 0, field, ...). load_demonstrations() calls it first.
void check_load_options(const LoadOptions& options);

/// Loads every path (by extension: .mat or .csv) and checks the set as a whole: the limits of
/// input_limits.hpp over all files, same dimension everywhere, 1 <= d <= kMaxInputDim, at
/// least 3 samples per demo, no NaN/Inf, strictly increasing time, end points that agree
/// within the tolerance.
Demonstrations load_demonstrations(const std::vector<std::string>& paths,
                                   const LoadOptions& options);

/// The checks of load_demonstrations on demonstrations built in code (e.g. the bundled
/// example): per-demo shapes, finiteness, time, then the set checks. Errors name demo.source.
void check_demonstrations(const Demonstrations& demos, const LoadOptions& options);

}  // namespace bmds::trainer
