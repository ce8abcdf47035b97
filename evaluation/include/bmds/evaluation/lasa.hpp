// LASA Handwriting Dataset access for the benchmark: where the dataset is, which shapes a folder
// holds, and its demonstrations (through the trainer's load_mat()).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "bmds/trainer/demonstration.hpp"

namespace bmds::evaluation {

/// The folder of LASA .mat files, the one rule every program and test uses: the first of
/// `given` (a command-line option), $BMDS_LASA_DIR and $BMDS_LASA_DIR_DEFAULT (ctest sets it to
/// the configured default, ../shared/lasa next to the checkout) that is not empty names the
/// dataset, as its mat/ folder or the folder that holds mat/. nullopt when that folder does not
/// exist; later candidates are not tried (a wrong path is an error, not a reason to look
/// elsewhere).
std::optional<std::string> find_lasa_mat_dir(const std::string& given = "");

/// The .mat file of `shape` (a file stem such as "Angle") in the dataset that
/// find_lasa_mat_dir(given) names; nullopt when the folder or the file does not exist.
std::optional<std::string> find_lasa_shape(const std::string& shape, const std::string& given = "");

/// Shape names (file stems) of the .mat files in `dir`, sorted.
std::vector<std::string> list_lasa_shapes(const std::string& dir);

/// The demonstrations of one LASA .mat file (trainer::load_mat), which must hold velocities.
/// Throws model::InputError naming the file and field.
trainer::Demonstrations read_lasa_mat(const std::string& path);

/// Every `step`-th sample of each demo (the LASA train/test protocol uses step 2).
trainer::Demonstrations subsample(const trainer::Demonstrations& demos, int step);

}  // namespace bmds::evaluation
