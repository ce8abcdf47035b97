#include "bmds/evaluation/plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>

#include "bmds/evaluation/bm_model.hpp"

namespace bmds::evaluation {
namespace fs = std::filesystem;
namespace {

std::string tag_of(const std::string& method) {
  std::string out;
  for (char c : method) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

void append_path(std::ostringstream& out, const Eigen::MatrixXd& pos) {
  for (Eigen::Index t = 0; t < pos.cols(); ++t) out << pos(0, t) << " " << pos(1, t) << "\n";
  out << "\n";
}

RolloutOptions plot_rollout(const ShapePlot& plot) {
  double duration = 0.0;
  for (const auto& d : plot.demos)
    duration = std::max(duration, d.time[d.time.size() - 1] - d.time[0]);
  RolloutOptions ro;
  ro.target = plot.target;
  ro.dt_s = 0.005;
  ro.time_limit_s = 3.0 * duration;
  ro.tolerance = 1e-3 * plot.box.diagonal();
  ro.divergence_radius = 10.0 * plot.box.diagonal();
  ro.record_every = 4;
  return ro;
}

// Streamlines: from a grid of seeds, equal-length steps along f / |f| (so slow regions show
// their direction too), stopping where f vanishes or the line leaves the box.
void write_streamlines(const MotionModel& m, const Box& box, std::ostringstream& lines,
                       std::ostringstream& arrows) {
  const int seeds = 14;
  const double h = 0.004 * box.diagonal();
  for (int j = 0; j < seeds; ++j) {
    for (int i = 0; i < seeds; ++i) {
      Eigen::Vector2d x(box.min[0] + (box.max[0] - box.min[0]) * (i + 0.5) / seeds,
                        box.min[1] + (box.max[1] - box.min[1]) * (j + 0.5) / seeds);
      Eigen::Vector2d dir = Eigen::Vector2d::Zero();
      int steps = 0;
      lines << x[0] << " " << x[1] << "\n";
      for (; steps < 40; ++steps) {
        const Eigen::VectorXd v = m.velocity(x);
        const double speed = v.norm();
        if (!(speed > 0.0) || !std::isfinite(speed)) break;
        dir = v / speed;
        x += h * dir;
        if ((x.array() < box.min.array()).any() || (x.array() > box.max.array()).any()) break;
        lines << x[0] << " " << x[1] << "\n";
      }
      lines << "\n";
      if (steps > 0) {
        arrows << x[0] - h * dir[0] << " " << x[1] - h * dir[1] << " " << h * dir[0] << " "
               << h * dir[1] << "\n";
      }
    }
  }
}

constexpr int kPanelPx = 560;          // a shape's figure: panels big enough to read
constexpr int kOverviewPanelPx = 300;  // the overview of all shapes

// What a panel shows; the key lists exactly these.
struct PanelContent {
  bool demos = false;       ///< demonstrations and roll-outs from their (perturbed) starts
  bool streamlines = true;  ///< the model is a dynamical system: its field as streamlines
  bool domain = false;      ///< the domain D of Eq. 4 (BM)
};

// Line styles shared by the panels and the key (set in kPreamble).
const char* kPreamble =
    "set style line 1 lc rgb 'black' lw 2\n"         // demonstrations
    "set style line 2 lc rgb '#d62728' lw 1.5\n"     // roll-outs from the demos' starts
    "set style line 3 lc rgb '#1f77b4' lw 1.2\n"     // roll-outs from perturbed starts
    "set style line 4 lc rgb '#a8a8a8' lw 0.8\n"     // streamlines
    "set style line 5 lc rgb 'black' pt 7 ps 1.2\n"  // the target
    "set palette defined (0 'white', 1 '#d9e6f2')\nset cbrange [0:1]\nunset colorbox\n"
    "unset key\nset size ratio -1\nset xlabel 'x1'\nset ylabel 'x2'\n";

// One panel's plot commands (title set by the caller), with paths relative to the plot folder.
std::string panel_script(const std::string& prefix, const std::string& tag, const Box& box,
                         const PanelContent& content) {
  std::ostringstream gp;
  gp << "set xrange [" << box.min[0] << ":" << box.max[0] << "]\n";
  gp << "set yrange [" << box.min[1] << ":" << box.max[1] << "]\n";
  gp << "plot ";
  if (content.domain) gp << "'" << prefix << "domain_" << tag << ".dat' with image, \\\n  ";
  if (content.streamlines) {
    gp << "'" << prefix << "stream_" << tag << ".dat' with lines ls 4, \\\n  ";
    gp << "'" << prefix << "arrow_" << tag
       << ".dat' with vectors head filled size screen 0.006,20 ls 4, \\\n  ";
  }
  if (content.demos) {
    gp << "'" << prefix << "demos.dat' with lines ls 1, \\\n  ";
    gp << "'" << prefix << "roll_" << tag << ".dat' with lines ls 2, \\\n  ";
    gp << "'" << prefix << "pert_" << tag << ".dat' with lines ls 3, \\\n  ";
  }
  gp << "'" << prefix << "target.dat' with points ls 5\n";
  return gp.str();
}

// The key: an empty plot in the strip at the bottom whose entries name the panels' elements.
int key_entries(const PanelContent& content) {
  return 1 + (content.demos ? 3 : 0) + (content.streamlines ? 1 : 0) + (content.domain ? 1 : 0);
}

// The key: an empty plot in the strip at the bottom whose entries name the panels' elements.
std::string key_script(const PanelContent& content, double height) {
  std::ostringstream gp;
  gp << "set origin 0,0\nset size 1," << height << "\nset size noratio\nunset border\n"
     << "unset tics\nunset xlabel\nunset ylabel\nunset title\nset xrange [0:1]\n"
     << "set yrange [0:1]\nset key center center horizontal Left reverse width 2\nplot ";
  if (content.demos) {
    gp << "NaN with lines ls 1 title 'demonstrations', "
       << "NaN with lines ls 2 title 'reproductions from the demos'' starts', "
       << "NaN with lines ls 3 title 'from perturbed starts', ";
  }
  if (content.streamlines) gp << "NaN with lines ls 4 title 'streamlines of the field', ";
  if (content.domain) {
    gp << "NaN with boxes fill solid lc rgb '#d9e6f2' title 'domain D (Eq. 4)', ";
  }
  gp << "NaN with points ls 5 title 'target'\n";
  return gp.str();
}

// Panels of panel_w x panel_h pixels in `cols` columns under a title strip, above a key strip
// (two columns of entries when the figure is wide enough, else one): the multiplot body,
// placed by screen coordinates, and the figure's size.
struct Figure {
  std::string body;
  int width = 0, height = 0;
};

struct Grid {
  int cols = 1;
  int panel_w = 0, panel_h = 0;
};

Figure layout(const std::string& title, const std::vector<std::string>& panels,
              const PanelContent& key, Grid grid, const std::string& panel_settings = "") {
  const int n = std::max<int>(1, static_cast<int>(panels.size()));
  const int cols = std::min(grid.cols, n);
  const int rows = (n + cols - 1) / cols;
  Figure f;
  f.width = cols * grid.panel_w;
  const int key_cols = f.width >= 1000 ? 2 : 1;  // gnuplot's estimate of the text widths
  const int title_px = 50, key_px = 16 + 20 * ((key_entries(key) + key_cols - 1) / key_cols);
  f.height = title_px + rows * grid.panel_h + key_px;
  const double w = f.width, h = f.height;
  std::ostringstream gp;
  gp << kPreamble << panel_settings << "set multiplot title '" << title << "' font ',14'\n";
  for (size_t i = 0; i < panels.size(); ++i) {
    const int row = static_cast<int>(i) / cols, col = static_cast<int>(i) % cols;
    gp << "set origin " << col * grid.panel_w / w << ","
       << (key_px + (rows - 1 - row) * grid.panel_h) / h << "\nset size " << grid.panel_w / w << ","
       << grid.panel_h / h << "\n"
       << panels[i];
  }
  gp << key_script(key, key_px / h) << "unset multiplot\n";
  f.body = gp.str();
  return f;
}

// A shape's panels: up to two columns, one wide panel alone; the height follows the box's
// aspect ratio (equal units on both axes) plus the room of tics, labels and the panel title.
Grid shape_grid(const Box& box, size_t panels) {
  Grid grid;
  grid.cols = 2;
  grid.panel_w = panels == 1 ? 800 : kPanelPx;
  const Eigen::VectorXd span = box.max - box.min;
  const double aspect = std::clamp(span[1] / span[0], 0.5, 1.5);
  grid.panel_h = static_cast<int>((grid.panel_w - 110) * aspect) + 100;
  return grid;
}

void run_gnuplot(const fs::path& dir, const std::string& script) {
  const std::string cmd =
      "cd '" + dir.string() + "' && gnuplot '" + script + "' 2> '" + script + ".log'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    throw std::runtime_error("gnuplot failed on " + (dir / script).string() + " (see " +
                             (dir / (script + ".log")).string() + ")");
  }
}

std::string terminals(const std::string& stem, const Figure& figure) {
  std::ostringstream gp;
  for (const char* terminal : {"pngcairo", "svg"}) {
    gp << "set terminal " << terminal << " noenhanced size " << figure.width << "," << figure.height
       << " font ',11'\n"
       << "set output '" << stem << (terminal[0] == 'p' ? ".png" : ".svg") << "'\n"
       << figure.body << "set output\n";
  }
  return gp.str();
}

// Perturbed starts: each demo start moved by up to 15% of the box size (same for all methods).
std::vector<Eigen::VectorXd> perturbed_starts(const ShapePlot& plot) {
  std::mt19937_64 rng(plot.seed);
  std::vector<Eigen::VectorXd> perturbed;
  const Eigen::VectorXd span = plot.box.max - plot.box.min;
  for (const auto& d : plot.demos) {
    Eigen::VectorXd s = d.pos.col(0);
    for (Eigen::Index i = 0; i < s.size(); ++i) {
      s[i] += std::uniform_real_distribution<double>(-0.15, 0.15)(rng) * span[i];
    }
    perturbed.push_back(s);
  }
  return perturbed;
}

// The domain D of Eq. 4 on a 120 x 120 grid over the box: 1 inside, 0 outside.
std::string domain_grid(const BmModel& bm, const Box& box) {
  std::ostringstream dom;
  const Eigen::VectorXd span = box.max - box.min;
  const int n = 120;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d x(box.min[0] + span[0] * (i + 0.5) / n,
                              box.min[1] + span[1] * (j + 0.5) / n);
      dom << x[0] << " " << x[1] << " " << (bm.in_domain(x) ? 1 : 0) << "\n";
    }
    dom << "\n";
  }
  return dom.str();
}

// Writes one model's data files (<tag> in their names) into `data`; returns what they hold.
PanelContent write_panel_data(const MotionModel& m, const ShapePlot& plot,
                              const std::vector<Eigen::VectorXd>& perturbed, const fs::path& data,
                              const std::string& tag) {
  PanelContent content;
  content.demos = !plot.demos.empty();
  content.streamlines = m.is_autonomous();
  if (content.demos) {
    const RolloutOptions ro = plot_rollout(plot);
    std::ostringstream roll, pert;
    for (const auto& d : plot.demos) append_path(roll, m.rollout(d.pos.col(0), ro).pos);
    for (const auto& s : perturbed) append_path(pert, m.rollout(s, ro).pos);
    write_text(data / ("roll_" + tag + ".dat"), roll.str());
    write_text(data / ("pert_" + tag + ".dat"), pert.str());
  }
  if (content.streamlines) {
    std::ostringstream lines, arrows;
    write_streamlines(m, plot.box, lines, arrows);
    write_text(data / ("stream_" + tag + ".dat"), lines.str());
    write_text(data / ("arrow_" + tag + ".dat"), arrows.str());
  }
  if (const auto* bm = dynamic_cast<const BmModel*>(&m)) {
    content.domain = true;
    write_text(data / ("domain_" + tag + ".dat"), domain_grid(*bm, plot.box));
  }
  return content;
}

}  // namespace

void plot_shape(const std::string& dir_name, const ShapePlot& plot) {
  if (plot.target.size() != 2) throw std::invalid_argument("plots: 2-D models only");
  const fs::path dir(dir_name);
  const fs::path data = dir / plot.shape;
  fs::create_directories(data);
  {
    std::ostringstream demos;
    for (const auto& d : plot.demos) append_path(demos, d.pos);
    write_text(data / "demos.dat", demos.str());
    write_text(data / "target.dat",
               std::to_string(plot.target[0]) + " " + std::to_string(plot.target[1]) + "\n");
  }
  const std::vector<Eigen::VectorXd> perturbed = perturbed_starts(plot);
  std::vector<std::string> panels;
  PanelContent key;
  key.streamlines = false;
  for (const MotionModel* m : plot.models) {
    const std::string tag = tag_of(m->name());
    const PanelContent content = write_panel_data(*m, plot, perturbed, data, tag);
    const std::string panel = panel_script(plot.shape + "/", tag, plot.box, content);
    write_text(data / ("panel_" + tag + ".gp"), panel);
    panels.push_back("set title '" + m->name() + "'\n" + panel);
    key.demos = key.demos || content.demos;
    key.streamlines = key.streamlines || content.streamlines;
    key.domain = key.domain || content.domain;
  }
  const Figure figure = layout(plot.title.empty() ? plot.shape : plot.title, panels, key,
                               shape_grid(plot.box, panels.size()));
  write_text(dir / (plot.shape + ".gp"), terminals(plot.shape, figure));
  run_gnuplot(dir, plot.shape + ".gp");
}

void plot_overview(const std::string& dir_name, const std::vector<std::string>& shapes,
                   const std::string& method) {
  const fs::path dir(dir_name);
  const std::string tag = tag_of(method);
  std::vector<std::string> panels;
  PanelContent key;
  key.streamlines = false;
  for (const auto& shape : shapes) {
    const std::string panel = shape + "/panel_" + tag + ".gp";
    if (fs::exists(dir / panel)) {
      panels.push_back("set title '" + shape + "'\nload '" + panel + "'\n");
      key.demos = key.demos || fs::file_size(dir / shape / "demos.dat") > 0;
      key.streamlines = key.streamlines || fs::exists(dir / shape / ("stream_" + tag + ".dat"));
      key.domain = key.domain || fs::exists(dir / shape / ("domain_" + tag + ".dat"));
    } else {  // the method has no model for this shape (e.g. training failed): an empty cell
      panels.push_back("set title '" + shape + " (no " + method +
                       " model)'\nset xrange [0:1]\nset yrange [0:1]\nplot 2 with lines\n");
    }
  }
  // Small panels: smaller tics, no axis labels (the shape figures have them).
  const Figure figure =
      layout(method + " on LASA", panels, key, {6, kOverviewPanelPx, kOverviewPanelPx},
             "set tics font ',8'\nunset xlabel\nunset ylabel\n");
  const std::string stem = "overview_" + tag;
  write_text(dir / (stem + ".gp"), terminals(stem, figure));
  run_gnuplot(dir, stem + ".gp");
}

}  // namespace bmds::evaluation
