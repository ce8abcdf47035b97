// The band width of the smooth field: merging runs at the widest candidate from which the
// initial model converges (a simulation decides, not the list), and the final width is chosen
// among the candidates by leave-one-demo-out error subject to the certificate.
#include <catch2/catch.hpp>
#include <limits>

#include "bmds/trainer/band_selection.hpp"
#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/initial_model.hpp"
#include "bmds/trainer/train.hpp"

using namespace bmds::trainer;

namespace {

struct Setup {
  TrainParameters params;
  Demonstrations demos = make_example_demonstrations(1);
  PreprocessedDemos pre;
  AlignedDemos aligned;
  Setup() {
    pre = preprocess(demos, params);
    aligned = align(pre, params.num_samples);
  }
};

}  // namespace

TEST_CASE("merging runs at the widest band width from which the initial model converges") {
  Setup s;
  MixtureBuilder builder(s.pre, s.aligned, s.params);
  const InitialModel initial = build_initial_model(builder, s.params, {});
  const auto starts = convergence_starts(s.pre, s.params, 8);
  const double widest = 32.0;
  REQUIRE(s.params.band_widths.back() == widest);
  CHECK(merging_band_width(initial.model, s.pre, s.params, starts) == widest);
  s.params.band_widths = {4.0, 2.0, 8.0};  // the order of the list does not matter
  CHECK(merging_band_width(initial.model, s.pre, s.params, starts) == 8.0);
  // The control: a start from which no width converges leaves the merging width as given.
  std::vector<Eigen::VectorXd> never = starts;
  never.push_back(Eigen::VectorXd::Constant(2, std::numeric_limits<double>::quiet_NaN()));
  CHECK(merging_band_width(initial.model, s.pre, s.params, never) == s.params.band_width);
}

TEST_CASE("the report says which width merging ran at and which width was chosen") {
  Setup s;
  const nlohmann::json r = train(s.demos, s.params).model.report;
  INFO(r["band_selection"].dump(1));
  CHECK(r["band_selection"]["merged_with"].get<double>() == 32.0);
  const double chosen = r["band_selection"]["band_width"].get<double>();
  bool certified = false;
  for (const auto& c : r["band_selection"]["candidates"])
    certified =
        certified || (c["band_width"].get<double>() == chosen && c.value("certified", false));
  CHECK(certified);
  s.params.band_widths.clear();  // --band-width: merged and shipped at band_width
  s.params.band_width = 4.0;
  const bmds::model::ModelFile fixed = train(s.demos, s.params).model;
  CHECK(fixed.field.band_width == 4.0);
  CHECK(fixed.report["band_selection"]["candidates"].empty());
}
