// Figures like the paper's Fig. 2 and 7, drawn by gnuplot from data files written here: per
// shape one panel per method with the learned field as streamlines, the domain D shaded (BM),
// the demonstrations, and roll-outs from the demos' starts and from perturbed starts, under a
// key that names each of them; and an overview grid of all shapes. PNG (pngcairo) and SVG.
#pragma once

#include <string>
#include <vector>

#include "bmds/evaluation/motion_model.hpp"
#include "bmds/evaluation/verifier.hpp"

namespace bmds::evaluation {

struct ShapePlot {
  std::string shape;              ///< names the files: <dir>/<shape>.png, .svg, .gp, <shape>/
  std::string title;              ///< the figure's title; empty: `shape`
  trainer::Demonstrations demos;  ///< may be empty: then no demos and no roll-outs are drawn
  Eigen::VectorXd target;
  Box box;                                 ///< the plotted area (enlarged demo box)
  std::vector<const MotionModel*> models;  ///< one panel each, in this order
  std::uint64_t seed = 1;                  ///< perturbed starts
};

/// Writes <dir>/<shape>/ (data files, one panel script per model), <dir>/<shape>.gp and runs
/// gnuplot, producing <dir>/<shape>.png and <dir>/<shape>.svg: square panels in at most two
/// columns, axes x1 and x2, and a key. 2-D only. Throws std::invalid_argument for another
/// dimension and std::runtime_error when gnuplot fails.
void plot_shape(const std::string& dir, const ShapePlot& plot);

/// An overview grid of the given shapes' panels of `method` (their data must have been
/// written by plot_shape into the same dir): <dir>/overview_<method>.png and .svg.
void plot_overview(const std::string& dir, const std::vector<std::string>& shapes,
                   const std::string& method);

}  // namespace bmds::evaluation
