// The code generator: exact literals, byte-reproducible output that matches the committed
// golden headers (drift test), validation that refuses bad models naming file and field.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bmds/codegen/float_literal.hpp"
#include "bmds/codegen/generate_header.hpp"
#include "bmds/model/field_digest.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/model/sha256.hpp"
#include "bmds/model/validate_model.hpp"
#include "support/fixture_models.hpp"

namespace {

using bmds::codegen::ScalarType;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in.good());
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::string data_path(const std::string& file) {
  return std::string(BMDS_TEST_DATA_DIR) + "/" + file;
}

std::string generate(const std::string& model_file, const std::string& name, ScalarType scalar) {
  const std::string path = data_path(model_file);
  bmds::codegen::HeaderOptions options;
  options.name = name;
  options.scalar = scalar;
  options.model_sha256 = bmds::model::Sha256::hex(read_text(path));
  return bmds::codegen::generate_header(bmds::model::read_model_file(path), options);
}

// The literals of `inline constexpr Scalar <name>[...] = { ... };`, parsed with strtod.
std::vector<double> parse_array(const std::string& header, const std::string& name) {
  const std::string start = "inline constexpr Scalar " + name + "[";
  const auto begin = header.find(start);
  REQUIRE(begin != std::string::npos);
  const auto open = header.find('{', begin), close = header.find("};", begin);
  std::string body = header.substr(open + 1, close - open - 1);
  body = std::regex_replace(body, std::regex("//[^\n]*"), "");
  std::vector<double> values;
  std::istringstream items(body);
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto first = item.find_first_not_of(" \n");
    if (first == std::string::npos) continue;
    item = item.substr(first, item.find_last_not_of(" \nf") - first + 1);
    char* end = nullptr;
    values.push_back(std::strtod(item.c_str(), &end));
    REQUIRE(*end == '\0');
  }
  return values;
}

template <typename T>
bool same_bits(double parsed, T want) {
  const T got = static_cast<T>(parsed);
  return std::memcmp(&got, &want, sizeof(T)) == 0 && static_cast<double>(got) == parsed;
}

}  // namespace

TEST_CASE("hex literals parse back to the same bits (double and float, subnormals, -0)") {
  const std::uint64_t seed = 7;
  INFO("seed " << seed);
  std::mt19937_64 rng(seed);
  std::vector<double> values = {0.0,
                                -0.0,
                                1.0,
                                -1.5,
                                M_PI,
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::max(),
                                1e-310};
  for (int i = 0; i < 20000; ++i) {
    std::uint64_t bits = rng();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  for (double v : values) {
    const std::string text = bmds::codegen::hex_literal(v);
    const double back = std::strtod(text.c_str(), nullptr);
    REQUIRE(std::memcmp(&back, &v, sizeof v) == 0);
    const auto f = static_cast<float>(v);
    if (!std::isfinite(f)) continue;
    std::string ftext = bmds::codegen::hex_literal(f);
    REQUIRE(ftext.back() == 'f');
    ftext.pop_back();
    REQUIRE(same_bits(std::strtod(ftext.c_str(), nullptr), f));
  }
  CHECK_THROWS_AS(bmds::codegen::hex_literal(std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(bmds::codegen::hex_literal(HUGE_VAL), std::invalid_argument);
  CHECK_THROWS_AS(bmds::codegen::hex_literal(-HUGE_VAL), std::invalid_argument);
}

TEST_CASE("the golden headers are exactly what the generator emits today (drift test)") {
  struct Golden {
    const char* model;
    const char* name;
    ScalarType scalar;
    const char* header;
  };
  const Golden goldens[] = {
      {"chain_d2_k8.json", "chain2", ScalarType::kDouble, "chain_d2_k8_double.hpp"},
      {"chain_d2_k8.json", "chain2f", ScalarType::kFloat, "chain_d2_k8_float.hpp"},
      {"chain_d6_k15.json", "chain6", ScalarType::kDouble, "chain_d6_k15_double.hpp"},
      {"chain_d6_k15.json", "chain6f", ScalarType::kFloat, "chain_d6_k15_float.hpp"},
      {"random_d3_k6.json", "random3", ScalarType::kDouble, "random_d3_k6_double.hpp"},
      {"example_trained.json", "example", ScalarType::kDouble, "example_trained_double.hpp"},
      {"example_trained.json", "examplef", ScalarType::kFloat, "example_trained_float.hpp"},
      {"example_lyapunov.json", "examplelyap", ScalarType::kDouble, "example_lyapunov_double.hpp"},
      {"example_lyapunov.json", "examplelyapf", ScalarType::kFloat, "example_lyapunov_float.hpp"},
      {"example_tree.json", "exampletree", ScalarType::kDouble, "example_tree_double.hpp"},
      {"example_tree.json", "exampletreef", ScalarType::kFloat, "example_tree_float.hpp"},
  };
  for (const auto& g : goldens) {
    INFO(g.header << " (regenerate with scripts/update_golden_headers)");
    const std::string fresh = generate(g.model, g.name, g.scalar);
    CHECK(fresh == read_text(std::string(BMDS_GOLDEN_DIR) + "/" + g.header));
    CHECK(fresh == generate(g.model, g.name, g.scalar));  // byte-reproducible
  }
}

TEST_CASE("the emitted literals are the packed model's values, bit for bit") {
  const std::string path = data_path("chain_d6_k15.json");
  const auto model = bmds::model::read_model_file(path);
  const auto packed = bmds::model::pack_model(model);
  const std::map<std::string, const std::vector<double>*> arrays = {
      {"kTarget", &packed.target},    {"kMuX", &packed.mu_x}, {"kInvChol", &packed.inv_chol},
      {"kLogNorm", &packed.log_norm}, {"kA", &packed.A},      {"kB", &packed.B},
      {"kNormal", &packed.normal}};
  for (const auto scalar : {ScalarType::kDouble, ScalarType::kFloat}) {
    const std::string header = generate("chain_d6_k15.json", "m", scalar);
    for (const auto& [name, want] : arrays) {
      INFO(name << (scalar == ScalarType::kFloat ? " (float)" : " (double)"));
      const auto got = parse_array(header, name);
      REQUIRE(got.size() == want->size());
      for (std::size_t i = 0; i < got.size(); ++i) {
        if (scalar == ScalarType::kDouble) {
          REQUIRE(same_bits(got[i], (*want)[i]));
        } else {
          REQUIRE(same_bits(got[i], static_cast<float>((*want)[i])));  // rounded once
        }
      }
    }
    std::vector<double> sigma;
    for (const auto& g : model.gaussians) {
      for (int r = 0; r < 2 * model.dim; ++r) {
        for (int c = 0; c < 2 * model.dim; ++c) sigma.push_back(g.sigma(r, c));
      }
    }
    const auto got_sigma = parse_array(header, "kSigma");
    REQUIRE(got_sigma.size() == sigma.size());
    for (std::size_t i = 0; i < sigma.size(); ++i) {
      if (scalar == ScalarType::kDouble) REQUIRE(same_bits(got_sigma[i], sigma[i]));
    }
  }
}

TEST_CASE("the banner names the generator version and the model hash, and no time") {
  const std::string header = generate("chain_d2_k8.json", "chain2", ScalarType::kFloat);
  const std::string hash = bmds::model::Sha256::hex(read_text(data_path("chain_d2_k8.json")));
  CHECK(header.rfind("// generated by bmds codegen " + bmds::codegen::generator_version() +
                         ", do not edit\n",
                     0) == 0);
  CHECK(header.find("// model sha256: " + hash) != std::string::npos);
  CHECK(header.find("rounded once to float") != std::string::npos);
  CHECK(header.find("#pragma once") != std::string::npos);
  CHECK(header.find("static_assert(bmds::kRuntimeFormatVersion == " +
                    std::to_string(bmds::kRuntimeFormatVersion)) != std::string::npos);
  CHECK(!std::regex_search(header,
                           std::regex("20[0-9][0-9]-[0-9][0-9]-[0-9][0-9]|[0-9]:[0-9][0-9]:")));
}

TEST_CASE("model names must be usable namespaces") {
  CHECK(bmds::codegen::is_valid_model_name("angle"));
  CHECK(bmds::codegen::is_valid_model_name("angle_2"));
  for (const char* bad :
       {"", "2angle", "an-gle", "namespace", "int", "std", "a__b", "_Angle", "a b"}) {
    INFO(bad);
    CHECK(!bmds::codegen::is_valid_model_name(bad));
  }
  const auto model = bmds::model::read_model_file(data_path("chain_d2_k8.json"));
  bmds::codegen::HeaderOptions options;
  options.name = "class";
  CHECK_THROWS_AS(bmds::codegen::generate_header(model, options), std::invalid_argument);
}

namespace {

// Expects validate_model to refuse, naming the file and the field.
void expect_refused(const bmds::model::ModelFile& model, const std::string& field,
                    const std::string& words) {
  try {
    bmds::model::validate_model(model, "bad.json");
    FAIL("validate_model accepted a bad model (" << field << ")");
  } catch (const bmds::model::InputError& e) {
    INFO(e.what());
    CHECK(e.file() == "bad.json");
    CHECK(e.field() == field);
    CHECK(std::string(e.what()).find(words) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("validation accepts the chain fixtures and refuses each kind of bad model") {
  const auto good = bmds::test::make_chain_model(2, 6, 11);
  const auto report = bmds::model::validate_model(good, "good.json");
  CHECK(report.condition_b_points > 100);
  CHECK(report.condition_c_points > 20);

  auto m = good;
  m.gaussians[2].sigma(0, 0) = -1.0;
  m.gaussians[2].sigma(1, 1) = -1.0;
  expect_refused(m, "gaussians[2].sigma", "not positive definite");

  m = good;
  m.gaussians[1].sigma(0, 1) += 1e-3;  // asymmetric
  expect_refused(m, "gaussians[1].sigma", "not symmetric");

  m = good;
  m.gaussians[3].v *= 2.0;
  expect_refused(m, "gaussians[3].v", "unit");

  m = good;
  m.gaussians[2].A(0, 0) += 0.1;
  expect_refused(m, "gaussians[2].A", "Eq. 7");

  m = good;
  m.gaussians[2].B[0] += 0.1;
  expect_refused(m, "gaussians[2].B", "Eq. 7");

  m = good;
  m.gaussians[0].A = -m.gaussians[0].A;  // symmetric part positive definite
  expect_refused(m, "gaussians[0].A", "condition (e)");

  m = good;
  m.gaussians[0].B *= 2.0;  // f(0) != 0
  expect_refused(m, "gaussians[0].B", "condition (a)");

  m = good;
  m.gaussians[0].mu[0] = 0.01;
  expect_refused(m, "gaussians[0].mu", "mu_x^1 = 0");

  m = good;
  m.delta = 0.0;
  expect_refused(m, "delta", "> 0");

  m = good;
  m.alpha = 1.5;
  expect_refused(m, "alpha", "(0, 1]");

  // A model that is well formed but unstable fails the sampled checks: its certificate does
  // not hold, so it is refused unless the caller asks for the report only.
  const auto unstable = bmds::test::make_random_model(3, 6, 3);
  bmds::model::ValidationOptions report_only;
  report_only.require_certificate = false;
  const auto lenient = bmds::model::validate_model(unstable, "bad.json", report_only);
  CHECK(lenient.condition_b_failures > 0);
  CHECK(lenient.sampled_summary.find("condition (b)") != std::string::npos);
  CHECK(lenient.certificate_problem == lenient.sampled_summary);
  CHECK(report.condition_b_failures == 0);
  CHECK(report.condition_c_failures == 0);
  CHECK(report.sampled_summary.empty());
  CHECK(report.certificate_problem.empty());
  expect_refused(unstable, "gaussians", "condition (b)");
}

TEST_CASE("validation judges (b) where the certificate states it: D's core, bound by the digest") {
  const auto trained = bmds::model::read_model_file(data_path("example_tree.json"));
  REQUIRE(bmds::model::certified_core_ratio(trained) == 2.0);  // b_core 1, alpha 0.5: 2-D
  bmds::model::ValidationOptions report_only;
  report_only.require_certificate = false;
  const auto core = bmds::model::validate_model(trained, "tree.json", report_only);
  CHECK(core.rim_skipped > 0);
  CHECK(core.condition_b_failures == 0);
  CHECK(core.certificate_problem.empty());
  // The control: the same model certified everywhere in D (no ratio, digest recomputed) is
  // judged on its rim too, where it was never required to satisfy (b).
  auto everywhere = trained;
  everywhere.report["certificate"].erase("b_core_ratio");
  everywhere.report["certificate"]["field_sha256"] = bmds::model::field_digest(everywhere);
  const auto whole = bmds::model::validate_model(everywhere, "tree.json", report_only);
  CHECK(whole.rim_skipped == 0);
  CHECK(whole.condition_b_points > core.condition_b_points);
  CHECK(whole.condition_b_failures > 0);
  // A widened rim is an edit of the certificate: it no longer binds this model.
  auto widened = trained;
  widened.report["certificate"]["b_core_ratio"] = 1e6;
  const auto edited = bmds::model::validate_model(widened, "tree.json", report_only);
  CHECK(edited.certificate_field == "report.certificate.field_sha256");
  CHECK(edited.rim_skipped == 0);
}
