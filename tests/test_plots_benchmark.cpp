#include <unistd.h>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "bmds/evaluation/benchmark.hpp"
#include "bmds/evaluation/dmp.hpp"
#include "bmds/evaluation/gmr_em.hpp"
#include "bmds/evaluation/lasa.hpp"
#include "bmds/evaluation/plots.hpp"
#include "support/lasa.hpp"

using namespace bmds::evaluation;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::string out(static_cast<size_t>(fs::file_size(p)), '\0');
  std::ifstream in(p, std::ios::binary);
  in.read(out.data(), static_cast<std::streamsize>(out.size()));
  return out;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Three quarter-circle arcs into the origin with velocities, 200 samples each.
bmds::trainer::Demonstrations arcs() {
  bmds::trainer::Demonstrations demos;
  for (double radius : {8.0, 10.0, 12.0}) {
    bmds::trainer::Demonstration d;
    const int n = 200;
    d.pos.resize(2, n);
    d.vel.resize(2, n);
    d.time.resize(n);
    for (int t = 0; t < n; ++t) {
      const double s = static_cast<double>(t) / (n - 1);  // 0..1 over 2 s
      const double phi = M_PI / 2 * s;
      const double r = radius * (1.0 - s);
      d.time[t] = 2.0 * s;
      d.pos.col(t) = Eigen::Vector2d(-r * std::cos(phi), r * std::sin(phi));
      const double dr = -radius / 2.0, dphi = M_PI / 4;
      d.vel.col(t) = Eigen::Vector2d(-dr * std::cos(phi) + r * std::sin(phi) * dphi,
                                     dr * std::sin(phi) + r * std::cos(phi) * dphi);
    }
    demos.push_back(d);
  }
  return demos;
}

}  // namespace

TEST_CASE("plot_shape writes a non-empty PNG and SVG through gnuplot") {
  const auto demos = arcs();
  GmrEmOptions g;
  g.num_gaussians = 3;
  INFO("seed " << g.seed);
  const GmrEm gmr(demos, Eigen::Vector2d::Zero(), g);
  const Dmp dmp(demos, Eigen::Vector2d::Zero(), DmpOptions{});
  ShapePlot plot;
  plot.shape = "Arcs";
  plot.demos = demos;
  plot.target = Eigen::Vector2d::Zero();
  plot.box = enlarge(demos_box(demos), 0.5);
  plot.models = {&gmr, &dmp};
  const fs::path dir = fresh_dir("bmds_plot_test");
  plot_shape(dir.string(), plot);
  const std::string png = slurp(dir / "Arcs.png");
  REQUIRE(png.size() > 5000);  // an empty 720x400 canvas compresses to far less
  CHECK(png.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0);
  const std::string svg = slurp(dir / "Arcs.svg");
  CHECK(svg.find("<svg") != std::string::npos);
  CHECK(svg.find("GMR-EM") != std::string::npos);
  CHECK(svg.find("<path") != std::string::npos);
  // The key names what the panels draw, and the axes are labelled.
  for (const char* text : {"demonstrations", "reproductions from the demos",
                           "from perturbed starts", "streamlines of the field", ">x1<", ">x2<"}) {
    INFO(text);
    CHECK(svg.find(text) != std::string::npos);
  }
  CHECK(svg.find("domain D") == std::string::npos);  // no BM panel: no domain in the key
  // Streamlines exist for the dynamical system only, not for the (phase-driven) DMP.
  CHECK(fs::file_size(dir / "Arcs" / "stream_GMR_EM.dat") > 0);
  CHECK_FALSE(fs::exists(dir / "Arcs" / "stream_DMP.dat"));
  plot_overview(dir.string(), {"Arcs"}, "GMR-EM");
  CHECK(fs::file_size(dir / "overview_GMR_EM.png") > 5000);
  fs::remove_all(dir);
}

TEST_CASE("benchmark on one LASA shape fills both protocols' tables") {
  const auto line = bmds::test::lasa_shape_or_skip("Line");
  if (!line) return;
  BenchmarkOptions o;
  o.lasa_dir = fs::path(*line).parent_path().string();
  o.shapes = {"Line"};
  o.methods = {"GMR-EM", "DMP"};
  o.default_k = 3;
  o.plots = false;
  o.verify_grid = 4;
  INFO("seed " << o.seed);
  const BenchmarkResult r = run_benchmark(o);
  REQUIRE(r.rows.size() == 4);
  for (const auto& row : r.rows) {
    INFO(row.protocol << " " << row.method);
    if (row.method == "GMR-EM") CHECK(row.size == 3);
    if (row.protocol == "paper") {
      CHECK(row.ebar > 0.0);
      CHECK(row.ebar_moving <= row.ebar);
      CHECK(row.verified_fraction >= 0.0);
      CHECK(std::isnan(row.rmse_test));
    } else {
      CHECK(row.rmse_test > 0.0);
      CHECK(row.dtwd_test > 0.0);
      CHECK(std::isnan(row.ebar));
    }
  }
  // A DMP converges to its goal from anywhere by construction.
  CHECK(r.rows[1].method == "DMP");
  CHECK(r.rows[1].verified_fraction == 1.0);
  const std::string md = benchmark_markdown(r);
  CHECK(md.find("| Line |") != std::string::npos);
  const std::string csv = benchmark_csv(r);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 5);
}

TEST_CASE("benchmark means compare the methods over the shapes that every method has") {
  // Hand-made rows: method B has no model on shape s3, where A's e_bar is large. The means must
  // leave s3 out for both methods (A: 0.2 over s1, s2, not 1.4 over all three) and say so.
  BenchmarkResult r;
  const auto row = [](const char* shape, const char* method, double ebar) {
    BenchmarkRow x;
    x.protocol = "paper";
    x.shape = shape;
    x.method = method;
    x.size = 3;
    x.ebar = x.ebar_moving = ebar;
    x.verified_fraction = 1.0;
    return x;
  };
  r.rows = {row("s1", "A", 0.1), row("s1", "B", 0.5), row("s2", "A", 0.3), row("s2", "B", 0.7),
            row("s3", "A", 3.8)};
  const std::string md = benchmark_markdown(r);
  INFO(md);
  CHECK(md.find("over the 2 shapes on which every method has a model (left out: s3)") !=
        std::string::npos);
  CHECK(md.find("| A | 0.2000 |") != std::string::npos);
  CHECK(md.find("| B | 0.6000 |") != std::string::npos);
  CHECK(md.find("| A | 1.4000 |") == std::string::npos);  // A over all its shapes: not compared
  const std::string summary = benchmark_summary(r);
  CHECK(summary.find("A: e_bar 0.2000;") != std::string::npos);
}
