#include "bmds/evaluation/plots.hpp"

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

// One panel's plot commands (title set by the caller), with paths relative to the plot folder.
std::string panel_script(const std::string& prefix, const std::string& tag, const Box& box,
                         bool autonomous, bool domain) {
  std::ostringstream gp;
  gp << "set xrange [" << box.min[0] << ":" << box.max[0] << "]\n";
  gp << "set yrange [" << box.min[1] << ":" << box.max[1] << "]\n";
  gp << "plot ";
  if (domain) gp << "'" << prefix << "domain_" << tag << ".dat' with image, \\\n  ";
  if (autonomous) {
    gp << "'" << prefix << "stream_" << tag << ".dat' with lines lc rgb '#a8a8a8' lw 0.8, \\\n  ";
    gp << "'" << prefix << "arrow_" << tag
       << ".dat' with vectors head filled size screen 0.006,20 lc rgb '#a8a8a8', \\\n  ";
  }
  gp << "'" << prefix << "demos.dat' with lines lc rgb 'black' lw 2, \\\n  ";
  gp << "'" << prefix << "roll_" << tag << ".dat' with lines lc rgb '#d62728' lw 1.5, \\\n  ";
  gp << "'" << prefix << "pert_" << tag << ".dat' with lines lc rgb '#1f77b4' lw 1.2, \\\n  ";
  gp << "'" << prefix << "target.dat' with points pt 7 ps 1 lc rgb 'black'\n";
  return gp.str();
}

const char* kPreamble =
    "unset key\nset size ratio -1\nset palette defined (0 'white', 1 '#d9e6f2')\n"
    "set cbrange [0:1]\nunset colorbox\nset tics font ',7'\n";

void run_gnuplot(const fs::path& dir, const std::string& script) {
  const std::string cmd =
      "cd '" + dir.string() + "' && gnuplot '" + script + "' 2> '" + script + ".log'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    throw std::runtime_error("gnuplot failed on " + (dir / script).string() + " (see " +
                             (dir / (script + ".log")).string() + ")");
  }
}

std::string terminals(const std::string& stem, int width, int height, const std::string& body) {
  std::ostringstream gp;
  gp << "set terminal pngcairo noenhanced size " << width << "," << height << " font ',9'\n"
     << "set output '" << stem << ".png'\n"
     << body << "set output\n"
     << "set terminal svg noenhanced size " << width << "," << height << " font ',9'\n"
     << "set output '" << stem << ".svg'\n"
     << body << "set output\n";
  return gp.str();
}

}  // namespace

void plot_shape(const std::string& dir_name, const ShapePlot& plot) {
  if (plot.target.size() != 2) throw std::invalid_argument("plots: 2-D models only");
  const fs::path dir(dir_name);
  const fs::path data = dir / plot.shape;
  fs::create_directories(data);
  const std::string prefix = plot.shape + "/";
  {
    std::ostringstream demos;
    for (const auto& d : plot.demos) append_path(demos, d.pos);
    write_text(data / "demos.dat", demos.str());
    write_text(data / "target.dat",
               std::to_string(plot.target[0]) + " " + std::to_string(plot.target[1]) + "\n");
  }
  // Perturbed starts: each demo start moved by up to 15% of the box size (same for all methods).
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
  const RolloutOptions ro = plot_rollout(plot);
  std::ostringstream body;
  body << kPreamble << "set multiplot layout 1," << plot.models.size() << " title '" << plot.shape
       << "'\n";
  for (const MotionModel* m : plot.models) {
    const std::string tag = tag_of(m->name());
    std::ostringstream roll, pert;
    for (const auto& d : plot.demos) append_path(roll, m->rollout(d.pos.col(0), ro).pos);
    for (const auto& s : perturbed) append_path(pert, m->rollout(s, ro).pos);
    write_text(data / ("roll_" + tag + ".dat"), roll.str());
    write_text(data / ("pert_" + tag + ".dat"), pert.str());
    if (m->is_autonomous()) {
      std::ostringstream lines, arrows;
      write_streamlines(*m, plot.box, lines, arrows);
      write_text(data / ("stream_" + tag + ".dat"), lines.str());
      write_text(data / ("arrow_" + tag + ".dat"), arrows.str());
    }
    const auto* bm = dynamic_cast<const BmModel*>(m);
    if (bm != nullptr) {  // the domain D of Eq. 4, shaded
      std::ostringstream dom;
      const int n = 120;
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const Eigen::Vector2d x(plot.box.min[0] + span[0] * (i + 0.5) / n,
                                  plot.box.min[1] + span[1] * (j + 0.5) / n);
          dom << x[0] << " " << x[1] << " " << (bm->in_domain(x) ? 1 : 0) << "\n";
        }
        dom << "\n";
      }
      write_text(data / ("domain_" + tag + ".dat"), dom.str());
    }
    const std::string panel =
        panel_script(prefix, tag, plot.box, m->is_autonomous(), bm != nullptr);
    write_text(data / ("panel_" + tag + ".gp"), panel);
    body << "set title '" << m->name() << "'\n" << panel;
  }
  body << "unset multiplot\n";
  const int n = static_cast<int>(std::max<size_t>(plot.models.size(), 1));
  write_text(dir / (plot.shape + ".gp"), terminals(plot.shape, 360 * n, 400, body.str()));
  run_gnuplot(dir, plot.shape + ".gp");
}

void plot_overview(const std::string& dir_name, const std::vector<std::string>& shapes,
                   const std::string& method) {
  const fs::path dir(dir_name);
  const std::string tag = tag_of(method);
  const int cols = std::min<int>(6, static_cast<int>(shapes.size()));
  const int rows = (static_cast<int>(shapes.size()) + cols - 1) / cols;
  std::ostringstream body;
  body << kPreamble << "set multiplot layout " << rows << "," << cols << " title '" << method
       << " on LASA - streamlines, domain D (shaded), demonstrations (black), roll-outs from "
          "the demo starts (red) and perturbed starts (blue)'\n";
  for (const auto& shape : shapes) {
    const std::string panel = shape + "/panel_" + tag + ".gp";
    if (fs::exists(dir / panel)) {
      body << "set title '" << shape << "'\nload '" << panel << "'\n";
    } else {  // the method has no model for this shape (e.g. training failed): an empty cell
      body << "set title '" << shape << " (no " << method << " model)'\nset xrange [0:1]\n"
           << "set yrange [0:1]\nplot 2 with lines\n";
    }
  }
  body << "unset multiplot\n";
  const std::string stem = "overview_" + tag;
  write_text(dir / (stem + ".gp"), terminals(stem, 300 * cols, 300 * rows + 40, body.str()));
  run_gnuplot(dir, stem + ".gp");
}

}  // namespace bmds::evaluation
