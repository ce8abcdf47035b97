// Writes the seed corpora of the fuzz targets into DIR/{csv,mat,model,codegen}: small valid
// inputs of every layout the readers accept, from synthetic data and the test fixtures
// (tests/data), never the LASA dataset. Each demonstration and model seed is checked to load:
// a seed the reader refuses would only teach the fuzzer the refusal.
//   make_fuzz_seeds DIR TEST_DATA_DIR
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "bmds/model/input_error.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "support/mat5_writer.hpp"

namespace fs = std::filesystem;
using bmds::test::mat5::Writer;

namespace {

void write(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// Two demos of `rows` samples in d dimensions, ending at the origin.
std::string csv(int d, int rows, bool demo, bool time, bool vel, const std::string& eol) {
  std::string out = "# a seed\n";
  if (demo) out += "demo,";
  if (time) out += "t,";
  for (int k = 1; k <= d; ++k) out += "x" + std::to_string(k) + (k < d || vel ? "," : "");
  for (int k = 1; k <= d && vel; ++k) out += "v" + std::to_string(k) + (k < d ? "," : "");
  out += eol;
  for (int n = 0; n < (demo ? 2 : 1); ++n) {
    for (int i = 0; i < rows; ++i) {
      const double s = 1.0 - i / (rows - 1.0);
      if (demo) out += std::to_string(n + 1) + ",";
      if (time) out += number(0.01 * i) + ",";
      for (int k = 0; k < d; ++k)
        out += number((k + 1.0 + 0.1 * n) * s) + (k + 1 < d || vel ? "," : "");
      for (int k = 0; k < d && vel; ++k) out += number(-(k + 1.0)) + (k + 1 < d ? "," : "");
      out += eol;
    }
  }
  return out;
}

std::string mat_demo(const Writer& w, int d, int samples, bool with_vel) {
  std::vector<double> pos, t;
  for (int s = 0; s < samples; ++s) {
    t.push_back(0.01 * s);
    for (int k = 0; k < d; ++k) pos.push_back((k + 1.0) * (samples - 1.0 - s) / (samples - 1.0));
  }
  std::vector<std::string> names = {"pos", "t"};
  std::vector<std::string> values = {w.doubles({d, samples}, pos), w.doubles({1, samples}, t)};
  if (with_vel) {
    names.push_back("vel");
    values.push_back(w.doubles({d, samples}, std::vector<double>(pos.size(), -1.0)));
  }
  return w.structure({1, 1}, names, values);
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string doubles(const std::vector<double>& values) {
  std::string out;
  for (const double v : values) out.append(reinterpret_cast<const char*>(&v), sizeof v);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_fuzz_seeds DIR TEST_DATA_DIR\n");
    return 2;
  }
  const fs::path dir(argv[1]);
  for (const char* t : {"csv", "mat", "model", "codegen"}) fs::create_directories(dir / t);
  int count = 0;
  try {
    bmds::trainer::LoadOptions with_dt;
    with_dt.dt = 0.01;
    const std::vector<std::string> csvs = {csv(2, 8, true, true, true, "\n"),
                                           csv(2, 8, false, true, false, "\r\n"),
                                           csv(3, 6, true, false, false, "\n"),
                                           csv(1, 5, false, false, true, "\r"),
                                           "\xEF\xBB\xBF" + csv(2, 5, false, true, false, "\n"),
                                           csv(12, 4, true, true, false, "\n")};
    for (const std::string& text : csvs) {
      bmds::trainer::parse_csv(text, "seed.csv", with_dt);  // throws if the seed is refused
      write(dir / "csv" / ("seed" + std::to_string(count++) + ".csv"), text);
    }
    for (const bool big : {false, true}) {
      const Writer w(big);
      const std::string dt = w.doubles({1, 1}, {0.01}, "dt");
      const std::string cells =
          w.cell({1, 2}, {mat_demo(w, 2, 12, true), mat_demo(w, 3, 8, false)}, "demos");
      const std::vector<std::string> mats = {w.header() + dt + cells,
                                             w.header() + w.compressed(dt) + w.compressed(cells)};
      for (const std::string& bytes : mats) {
        bmds::trainer::parse_mat(bytes, "seed.mat");
        write(dir / "mat" / ("seed" + std::to_string(count++) + ".mat"), bytes);
      }
    }
    for (const auto& entry : fs::directory_iterator(argv[2])) {
      if (entry.path().extension() != ".json") continue;
      const std::string text = slurp(entry.path());
      bmds::model::parse_model_file(text, entry.path().string());
      write(dir / "model" / entry.path().filename(), text);
      ++count;
    }
    const double inf = std::numeric_limits<double>::infinity();
    const std::vector<std::pair<std::string, std::vector<double>>> names = {
        {"angle", {0.0, -0.0, 1.0, M_PI, 1e-310, 5e-324}},
        {"my_robot_v2", {1.7976931348623157e308, 3.5e38, -1e-45, 1e38}},
        {"exp", {std::nan(""), inf, -inf}},
        {"Scalar", {0.1, 1.0 / 3.0}},
        {"a__b", {}},
        {"_x", {}},
        {"9lives", {}},
        {"namespace", {}}};
    for (const auto& [name, values] : names) {
      write(dir / "codegen" / ("seed" + std::to_string(count++)),
            name + std::string(1, '\0') + doubles(values));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_fuzz_seeds: %s\n", e.what());
    return 1;
  }
  std::printf("make_fuzz_seeds: %d seeds in %s\n", count, dir.c_str());
  return 0;
}
