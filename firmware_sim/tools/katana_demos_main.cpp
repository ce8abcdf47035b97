// bmds_katana_demos: writes the Katana obstacle-task demonstrations (joint space) in the
// project's CSV format, for `bmds train`.
#include <cstdio>
#include <exception>

#include "bmds/firmware_sim/katana_task.hpp"
#include "bmds/model/atomic_write.hpp"
#include "cli_args.hpp"

using namespace bmds::fw;

static const char kUsage[] =
    "usage: bmds_katana_demos --out FILE.csv [--count N (3..5 recommended)] [--seed S] [--dt S]\n";

int main(int argc, char** argv) {
  cli::Args args(argc, argv, {"out", "count", "seed", "dt"}, kUsage);
  if (!args.has("out")) args.die("--out is required");
  const double count = args.number("count", 5);
  if (count < 1 || count > 50 || count != static_cast<int>(count))
    args.die("--count must be an integer within 1..50");
  const double seed = args.number("seed", 1);
  if (seed < 0 || seed != static_cast<double>(static_cast<std::uint64_t>(seed)))
    args.die("--seed must be a non-negative integer");
  const double dt = args.number("dt", 0.01);
  if (!(dt >= 0.001 && dt <= 0.1)) args.die("--dt must be within 0.001..0.1 s");
  try {
    const katana::Task task;
    const auto demos =
        katana::generate_demos(task, static_cast<int>(count), static_cast<std::uint64_t>(seed), dt);
    bmds::model::write_file_atomically(args.text("out", ""), katana::demos_to_csv(demos));
    const auto goal = katana::target_joints(task);
    std::printf("katana demos: %zu written to %s (seed %.0f)\n", demos.size(),
                args.text("out", "").c_str(), seed);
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
