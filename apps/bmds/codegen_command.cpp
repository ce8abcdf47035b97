// `bmds codegen MODEL -o HEADER --name NAME --scalar double|float` (docs/codegen.md).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "bmds/codegen/checked_header.hpp"
#include "bmds/model/atomic_write.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/printable.hpp"
#include "bmds/model/read_file.hpp"
#include "bmds/model/sha256.hpp"
#include "commands.hpp"

namespace bmds::app {
namespace {

struct CodegenArgs {
  std::string model_path;
  std::string output_path;
  std::string name;
  std::string scalar = "double";
  int check_samples = 200;
  bool strict = false;
  bool allow_uncertified = false;
};

int run_codegen(const CodegenArgs& args) {
  model::check_output_path(args.output_path, {args.model_path});
  // One read: the header's hash is of the very bytes that were validated.
  const std::string bytes = model::read_file(args.model_path, model::kMaxModelFileBytes);
  const model::ModelFile model = model::parse_model_file(bytes, args.model_path);
  model::ValidationOptions validation;  // the validator `bmds verify` runs, with its options
  validation.samples_per_gaussian = args.check_samples;
  validation.strict = args.strict;
  validation.require_certificate = !args.allow_uncertified;
  codegen::HeaderOptions options;
  options.name = args.name;
  options.scalar =
      args.scalar == "float" ? codegen::ScalarType::kFloat : codegen::ScalarType::kDouble;
  options.model_sha256 = model::Sha256::hex(bytes);
  const codegen::CheckedHeader checked =
      codegen::generate_checked_header(model, args.model_path, options, validation,
                                       "--allow-uncertified, ALLOW_UNCERTIFIED in bm_add_model,");
  const model::ValidationReport& report = checked.report;
  model::write_file_atomically(args.output_path, checked.text);
  if (!report.certificate_problem.empty()) {
    std::cerr << "bmds codegen: warning: " << args.model_path << ": " << report.certificate_problem
              << " (the header is written because of --allow-uncertified)\n";
  } else if (!report.sampled_summary.empty()) {
    std::cerr << "bmds codegen: warning: " << args.model_path << ": " << report.sampled_summary
              << " (at most 1% of the points: the header is written; --strict refuses it)\n";
  }
  std::cerr << "bmds codegen: " << args.output_path << ": namespace " << args.name
            << ", d = " << model.dim << ", K = " << model.gaussians.size() << ", " << args.scalar
            << "; ";
  if (args.check_samples == 0) {
    std::cerr << "sampled checks skipped\n";
  } else {
    std::cerr << "sampled checks: (b) failed at " << report.condition_b_failures << " of "
              << report.condition_b_points << " points, (c) at " << report.condition_c_failures
              << " of " << report.condition_c_points << ", " << report.boundary_band_skipped
              << " points on a boundary band skipped, " << report.rim_skipped
              << " in D's rim (no (b) stated there)\n";
  }
  return 0;
}

}  // namespace

void add_codegen_command(CLI::App& app, Commands& commands) {
  auto args = std::make_shared<CodegenArgs>();
  CLI::App* cmd = app.add_subcommand(
      "codegen",
      "Generate a constexpr C++17 header for a trained model (validated first: SPD "
      "covariances, dimensions, conditions (a), (e) and sampled (b), (c) of Theorem 1)");
  cmd->add_option("model", args->model_path, "Model file written by `bmds train` (bmds-model JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", args->output_path, "Header to write (atomically)")->required();
  cmd->add_option("--name", args->name,
                  "Model name: the header's namespace (a C++ identifier, e.g. angle)")
      ->required()
      ->check([](const std::string& name) {
        const auto problem = codegen::model_name_problem(name);
        return problem ? model::printable(name) + " cannot name the model's namespace: " + *problem
                       : std::string();
      });
  cmd->add_option("--scalar", args->scalar,
                  "Scalar type of the header: double, or float (rounded once from double)")
      ->check(CLI::IsMember({"double", "float"}))
      ->capture_default_str();
  cmd->add_option("--check-samples", args->check_samples,
                  "Sampled points per Gaussian for conditions (b) and (c); 0 skips them")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  cmd->add_flag("--strict", args->strict,
                "Refuse the model when the sampled checks of (b) or (c) find a violation too "
                "(by default a share of at most 1% is reported as a warning, as the trainer does)");
  cmd->add_flag("--allow-uncertified", args->allow_uncertified,
                "Write the header although the model's stability certificate does not hold (the "
                "model file states so in report.certificate.holds, or more than 1% of the sampled "
                "points fail (b) or (c)); by default such a model is refused");
  cmd->callback([args, &commands] { commands.run = [args] { return run_codegen(*args); }; });
}

}  // namespace bmds::app
