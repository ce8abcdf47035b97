#include "katana_plots.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "bmds/model/atomic_write.hpp"

namespace bmds::fw::katana {

namespace {

/// The box's twelve edges as gnuplot line segments (3-D), blocks separated by blank lines.
std::string box_edges(const BoxObstacle& box) {
  const Eigen::Vector3d& lo = box.min_m;
  const Eigen::Vector3d& hi = box.max_m;
  std::ostringstream out;
  auto corner = [&](int i) {
    return Eigen::Vector3d((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                           (i & 4) ? hi.z() : lo.z());
  };
  for (int a = 0; a < 8; ++a)
    for (int bit = 1; bit < 8; bit <<= 1)
      if ((a & bit) == 0) {
        const Eigen::Vector3d p = corner(a), q = corner(a | bit);
        out << p.x() << " " << p.y() << " " << p.z() << "\n"
            << q.x() << " " << q.y() << " " << q.z() << "\n\n";
      }
  return out.str();
}

std::string base_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

std::vector<std::string> write_plots(const std::string& prefix, const PlotData& data,
                                     const Task& task) {
  const std::filesystem::path dir = std::filesystem::path(prefix).parent_path();
  const std::string stem = base_name(prefix);
  std::string starts;
  char buf[128];
  for (const auto& s : data.starts) {
    std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f\n", s.x(), s.y(), s.z());
    starts += buf;
  }
  model::write_file_atomically(prefix + "_joints.dat", data.joints);
  model::write_file_atomically(prefix + "_tool_paths.dat", data.tool_paths);
  model::write_file_atomically(prefix + "_box.dat", box_edges(task.box));
  model::write_file_atomically(prefix + "_starts.dat", starts);

  const Eigen::Vector3d& lo = task.box.min_m;
  const Eigen::Vector3d& hi = task.box.max_m;
  const Eigen::Vector3d& t = task.target_m;
  std::ostringstream gp;
  gp << "# bmds_katana_sim figures; run: gnuplot " << stem << "_plots.gp\n"
     << "set terminal pngcairo noenhanced size 1500,900 font ',9'\n"
     << "set output '" << stem << "_joints.png'\n"
     << "set multiplot layout 2,3 title 'Katana run 1: measured joint angles (solid) and DS "
        "reference (dashed), joint limits (grey)'\n"
     << "set xlabel 't [s]'\nset ylabel 'angle [rad]'\nunset key\n";
  for (int j = 0; j < kJoints; ++j) {
    gp << "set title 'joint " << j + 1 << "'\n"
       << "plot '" << stem << "_joints.dat' using 1:" << j + 2
       << " with lines lw 2 lc rgb '#1f77b4', '' using 1:" << j + 2 + kJoints
       << " with lines dt 2 lc rgb '#d62728', " << kMinAngleRad[j]
       << " with lines lc rgb '#a0a0a0', " << kMaxAngleRad[j] << " with lines lc rgb '#a0a0a0'\n";
  }
  gp << "unset multiplot\nset output\n"
     << "set terminal pngcairo noenhanced size 1500,550 font ',9'\n"
     << "set output '" << stem << "_tool_path.png'\n"
     << "set multiplot layout 1,3 title 'Katana tool paths of every run (blue), starts (green), "
        "target (black), box obstacle (red)'\n"
     << "set title '3-D'\nset xlabel 'x [m]'\nset ylabel 'y [m]'\nset zlabel 'z [m]'\n"
     << "set view equal xyz\nset view 60,300\nset xtics 0.05\n"
     << "splot '" << stem << "_tool_paths.dat' with lines lc rgb '#1f77b4', '" << stem
     << "_box.dat' with lines lw 2 lc rgb '#d62728', '" << stem
     << "_starts.dat' with points pt 7 ps 0.6 lc rgb '#2ca02c', '-' with points pt 7 ps 1.2 "
        "lc rgb 'black'\n"
     << t.x() << " " << t.y() << " " << t.z() << "\ne\n"
     << "set xtics autofreq\n";
  auto panel = [&](const char* title, int a, int b, const char* la, const char* lb) {
    const double lo_a = lo[a], hi_a = hi[a], lo_b = lo[b], hi_b = hi[b];
    gp << "set title '" << title << "'\nset xlabel '" << la << "'\nset ylabel '" << lb << "'\n"
       << "set object 1 rect from " << lo_a << "," << lo_b << " to " << hi_a << "," << hi_b
       << " fs solid 0.25 fc rgb '#d62728' behind\n"
       << "plot '" << stem << "_tool_paths.dat' using " << a + 1 << ":" << b + 1
       << " with lines lc rgb '#1f77b4', '" << stem << "_starts.dat' using " << a + 1 << ":"
       << b + 1
       << " with points pt 7 ps 0.6 lc rgb '#2ca02c', '-' with points pt 7 ps 1.2 lc "
          "rgb 'black'\n"
       << t[a] << " " << t[b] << "\ne\n"
       << "unset object 1\n";
  };
  panel("top view", 0, 1, "x [m]", "y [m]");
  panel("side view (looking along x)", 1, 2, "y [m]", "z [m]");
  gp << "unset multiplot\nset output\n";
  const std::string script = prefix + "_plots.gp";
  model::write_file_atomically(script, gp.str());

  const std::string cd = dir.empty() ? std::string(".") : dir.string();
  const std::string command =
      "cd '" + cd + "' && gnuplot '" + stem + "_plots.gp' 2> '" + stem + "_plots.log'";
  if (std::system(command.c_str()) != 0)
    throw std::runtime_error("gnuplot failed on " + script + " (see " + prefix + "_plots.log)");
  std::vector<std::string> figures = {prefix + "_joints.png", prefix + "_tool_path.png"};
  for (const auto& f : figures)
    if (!std::filesystem::exists(f) || std::filesystem::file_size(f) == 0)
      throw std::runtime_error("gnuplot wrote no " + f + " (see " + prefix + "_plots.log)");
  return figures;
}

}  // namespace bmds::fw::katana
