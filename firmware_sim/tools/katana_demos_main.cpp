// bmds_katana_demos: writes the Katana obstacle-task demonstrations (joint space) in the
// project's CSV format, for `bmds train`.
#include <cstdio>
#include <exception>
#include <optional>

#include "bmds/firmware_sim/katana_task.hpp"
#include "bmds/model/atomic_write.hpp"
#include "tool_cli.hpp"

using namespace bmds::fw;

int main(int argc, char** argv) {
  CLI::App app{
      "Writes the Katana obstacle-task demonstrations (joint space) as CSV for "
      "`bmds train`."};
  std::string out;
  int count = 5;
  std::uint64_t seed = 1;
  double dt = 0.01;
  app.add_option("--out", out, "CSV file to write (atomically)")->required();
  app.add_option("--count", count, "Demonstrations (3..5 recommended)")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  app.add_option("--seed", seed, "Seed of the human-like variation")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--dt", dt, "Sample period [s]")
      ->check(CLI::Range(0.001, 0.1) & cli::finite())
      ->capture_default_str();
  if (const std::optional<int> exit = cli::parse(app, argc, argv)) return *exit;
  try {
    const katana::Task task;
    const auto demos = katana::generate_demos(task, count, seed, dt);
    bmds::model::write_file_atomically(out, katana::demos_to_csv(demos));
    const auto goal = katana::target_joints(task);
    std::printf("katana demos: %zu written to %s (seed %llu)\n", demos.size(), out.c_str(),
                static_cast<unsigned long long>(seed));
    std::printf("target joints [rad]:");
    for (double g : goal) std::printf(" %.4f", g);
    std::printf("\n");
    for (std::size_t d = 0; d < demos.size(); ++d)
      std::printf(
          "demo %zu: %.2f s, %zu samples, min clearance %.3f m, max joint speed %.2f rad/s\n",
          d + 1, demos[d].t_s.back(), demos[d].t_s.size(), demos[d].min_clearance_m,
          demos[d].max_speed_rad_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bmds_katana_demos: %s\n", e.what());
    return 1;
  }
  return 0;
}
