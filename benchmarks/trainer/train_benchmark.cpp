// Trains BM on every LASA shape of a folder and prints a Markdown table: K, both e_bar forms,
// training seconds (wall, and CPU seconds of this process: on a loaded machine the wall time
// includes waiting for a core), merge attempts, validation counts, convergence.
//
//   bmds_train_benchmark [LASA_MAT_DIR] [--restarts R] [--samples T] [--seed S] [--b-core C]
//                        [--no-retry-changed] [--paper-field] [--only Shape1,Shape2]
//
// The folder (the mat/ folder or its parent) defaults to $BMDS_LASA_DIR. A shape whose training
// fails is reported as refused, with the trainer's reason.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "bmds/evaluation/lasa.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "bmds/trainer/train.hpp"

namespace fs = std::filesystem;
using namespace bmds::trainer;

int main(int argc, char** argv) {
  std::string dir;
  std::string only;  // comma-separated shape names
  TrainParameters params;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--restarts" && i + 1 < argc) {
      params.restarts = std::atoi(argv[++i]);
    } else if (arg == "--samples" && i + 1 < argc) {
      params.num_samples = std::atoi(argv[++i]);
    } else if (arg == "--seed" && i + 1 < argc) {
      params.seed = std::strtoull(argv[++i], nullptr, 10);
    } else if (arg == "--paper-field") {
      params.smooth_field = false;
    } else if (arg == "--no-retry-changed") {
      params.context_keys = false;
    } else if (arg == "--retry-changed") {
      params.context_keys = true;
    } else if (arg == "--b-core" && i + 1 < argc) {
      params.b_core = std::atof(argv[++i]);
    } else if (arg == "--only" && i + 1 < argc) {
      only = argv[++i];
    } else {
      dir = arg;
    }
  }
  const auto found = bmds::evaluation::find_lasa_mat_dir(dir);
  if (!found) {
    std::fprintf(stderr,
                 "LASA dataset not found (give it as the first argument or set "
                 "BMDS_LASA_DIR)\n");
    return 2;
  }
  dir = *found;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == ".mat") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::printf("restarts %d, T %d, seed %llu\n\n", params.restarts, params.num_samples,
              static_cast<unsigned long long>(params.seed));
  std::printf(
      "| shape | K | e_bar | e_bar literal | e_max | seconds | CPU s | attempts | accepted | "
      "validation (b) / (c) / (d2) failed | converged "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n");
  double sum_k = 0.0, sum_e = 0.0, sum_s = 0.0, sum_cpu = 0.0, max_s = 0.0;
  int trained = 0;
  for (const fs::path& file : files) {
    const std::string shape = file.stem().string();
    if (!only.empty() && ("," + only + ",").find("," + shape + ",") == std::string::npos) continue;
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    try {
      const Demonstrations demos = load_demonstrations({file.string()}, LoadOptions{});
      const TrainingResult result = train(demos, params);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
      const TrainingReport& r = result.report;
      const CheckCounts& v = r.validation.counts;
      std::printf(
          "| %s | %d | %.4f | %.4f | %.4f | %.2f | %.2f | %ld | %ld | %ld / %ld / %ld | %d/%d |\n",
          shape.c_str(), r.K, r.e_bar, r.e_bar_literal, r.e_max, seconds, cpu, r.merges.attempts,
          r.merges.accepted, v.b.failed, v.c.failed, v.d2.failed, r.convergence.converged,
          r.convergence.starts);
      sum_k += r.K;
      sum_e += r.e_bar;
      sum_s += seconds;
      sum_cpu += cpu;
      max_s = std::max(max_s, seconds);
      ++trained;
    } catch (const std::exception& e) {
      std::string why = e.what();
      if (why.size() > 90) why = why.substr(0, 90) + "...";
      std::printf("| %s | refused: %s | | | | | | | | | |\n", shape.c_str(), why.c_str());
    }
    std::fflush(stdout);
  }
  if (trained > 0) {
    std::printf(
        "\n%d shapes trained: mean K %.2f, mean e_bar %.4f, mean %.2f s (CPU %.2f s), max %.2f s "
        "per shape\n",
        trained, sum_k / trained, sum_e / trained, sum_s / trained, sum_cpu / trained, max_s);
  }
  return 0;
}
