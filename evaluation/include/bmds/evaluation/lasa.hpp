// LASA Handwriting Dataset access for the benchmark: where the dataset is, which shapes a folder
// holds, and its demonstrations (through the trainer's load_mat()).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bmds/trainer/demonstration.hpp"

namespace bmds::evaluation {

/// The folder of .mat files: $BMDS_LASA_DIR or $BMDS_LASA_DIR_DEFAULT (each either the mat/
/// folder itself or its parent); nullopt when neither names an existing folder.
std::optional<std::string> find_lasa_mat_dir();

/// Shape names (file stems) of the .mat files in `dir`, sorted.
std::vector<std::string> list_lasa_shapes(const std::string& dir);

/// The demonstrations of one LASA .mat file (trainer::load_mat), which must hold velocities.
/// Throws model::InputError naming the file and field.
trainer::Demonstrations read_lasa_mat(const std::string& path);

/// Every `step`-th sample of each demo (the LASA train/test protocol uses step 2).
trainer::Demonstrations subsample(const trainer::Demonstrations& demos, int step);

}  // namespace bmds::evaluation
