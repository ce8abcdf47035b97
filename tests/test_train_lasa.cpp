// BM at its defaults (the smooth field) on every LASA shape found in ../shared/lasa (or
// $BMDS_LASA_DIR): training ends with every condition satisfied and e_bar <= e_max, and
// trajectories from the demo starts and from a 16 x 16 grid over the demos' box enlarged by 50%
// converge (integrated here, independently of the trainer's own check). Multi_Models shapes train
// one model each, with a chain per pattern group. Under the paper's field: GShape with
// demos 1-4, whose initial model fails (c), trains after the repair of the initial model and is
// refused without it; CShape's first validation refutes the certificate at one point, which a
// validation round repairs. Skipped where the dataset is absent (failed under CI:
// tests/support/lasa.hpp).
#include <algorithm>
#include <catch2/catch.hpp>

#include "bmds/evaluation/bm_model.hpp"
#include "bmds/evaluation/verifier.hpp"
#include "bmds/trainer/load_demonstrations.hpp"
#include "bmds/trainer/train.hpp"
#include "support/lasa.hpp"
#include "support/trajectories.hpp"

using namespace bmds::trainer;

namespace {

bool load_shape(const std::string& shape, Demonstrations& demos) {
  const auto path = bmds::test::lasa_shape_or_skip(shape);
  if (!path) return false;
  demos = load_demonstrations({*path}, LoadOptions{});
  return true;
}

// The paper's field (Eq. 10), where a test is about its regions or its checks.
TrainParameters paper_field() {
  TrainParameters p;
  p.smooth_field = false;
  return p;
}

TrainingResult check_trains_and_converges(const Demonstrations& demos,
                                          const TrainParameters& params = TrainParameters{}) {
  const TrainingResult result = train(demos, params);
  const nlohmann::json& r = result.model.report;
  INFO("report: K = " << r["K"] << ", e_bar = " << r["e_bar"] << ", validation "
                      << r["validation"].dump());
  CHECK(r["e_bar"].get<double>() <= r["e_max"].get<double>());
  CHECK(r["validation"]["a"].get<bool>());
  CHECK(r["validation"]["e"].get<bool>());
  CHECK(r["validation"]["c"]["failed"].get<long>() == 0);
  CHECK(r["certificate"]["holds"].get<bool>());  // what bmds codegen asks of it
  // (b) exceptions of the initial model are reported, never more than 1% of the points.
  CHECK(r["validation"]["b"]["failed"].get<long>() * 100 <=
        r["validation"]["b"]["checked"].get<long>());

  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  std::vector<Eigen::VectorXd> starts;
  for (const Demonstration& d : demos) {
    lo = lo.cwiseMin(d.pos.rowwise().minCoeff());
    hi = hi.cwiseMax(d.pos.rowwise().maxCoeff());
    starts.push_back(d.pos.col(0));
  }
  const Eigen::Vector2d centre = 0.5 * (lo + hi), half = 0.75 * (hi - lo);
  for (const Eigen::VectorXd& s : bmds::test::grid_starts(centre - half, centre + half, 16)) {
    starts.push_back(s);
  }
  const auto roll =
      bmds::test::rollouts(result.model, starts, 0.01 * (hi - lo).norm(), 0.005, 120.0);
  INFO(roll.failed.size() << " of " << roll.starts << " starts do not converge");
  CHECK(roll.converged == roll.starts);
  return result;
}

}  // namespace

#define BMDS_LASA_SHAPE(name)                                                                      \
  TEST_CASE("LASA " #name ": BM trains, every condition holds, trajectories converge", "[lasa]") { \
    Demonstrations demos;                                                                          \
    if (load_shape(#name, demos)) check_trains_and_converges(demos);                               \
  }

BMDS_LASA_SHAPE(Angle)
BMDS_LASA_SHAPE(BendedLine)
BMDS_LASA_SHAPE(CShape)
BMDS_LASA_SHAPE(DoubleBendedLine)
BMDS_LASA_SHAPE(heee)
BMDS_LASA_SHAPE(JShape)
BMDS_LASA_SHAPE(JShape_2)
BMDS_LASA_SHAPE(Leaf_1)
BMDS_LASA_SHAPE(Line)
BMDS_LASA_SHAPE(LShape)
BMDS_LASA_SHAPE(NShape)
BMDS_LASA_SHAPE(PShape)
BMDS_LASA_SHAPE(RShape)
BMDS_LASA_SHAPE(Saeghe)
BMDS_LASA_SHAPE(Sharpc)
BMDS_LASA_SHAPE(Sine)
BMDS_LASA_SHAPE(Spoon)
BMDS_LASA_SHAPE(Sshape)
BMDS_LASA_SHAPE(Worm)
BMDS_LASA_SHAPE(Zshape)

TEST_CASE("LASA GShape: BM trains, every condition holds, trajectories converge", "[lasa]") {
  Demonstrations demos;
  if (!load_shape("GShape", demos)) return;
  const TrainingReport report = check_trains_and_converges(demos).report;
  // Its acceptance set finds (c) failing on Phi^K near the demos' start, where the merges'
  // planes do not look: those points join the merges' plane points (170 of 190 merges were
  // undone without them, K 28).
  CHECK(report.check_set.plane_points_added > 0);
  CHECK(report.K <= 22);
  // The control: the paper's field keeps its check as it was, and adds none.
  CHECK(train(demos, paper_field()).report.check_set.plane_points_added == 0);
}

TEST_CASE("LASA Multi_Models: one model each, a chain per pattern group from G^1", "[lasa]") {
  const std::vector<std::pair<const char*, std::vector<std::vector<int>>>> shapes{
      {"Multi_Models_1", {{1, 2, 3}, {4, 5}, {6, 7}}},
      {"Multi_Models_2", {{1, 2, 3, 4}, {5, 6, 7}}},
      {"Multi_Models_4", {{1, 2, 3, 4}, {5, 6, 7}}}};
  for (const auto& [shape, groups] : shapes) {
    Demonstrations demos;
    if (!load_shape(shape, demos)) return;
    INFO(shape);
    const TrainingResult result = check_trains_and_converges(demos);
    CHECK(result.report.patterns == groups);
    const std::vector<int>& parents = result.model.parents;
    CHECK(std::count(parents.begin(), parents.end(), 0) == static_cast<long>(groups.size()));
  }
}

TEST_CASE(
    "LASA GShape demos 1-4: refused without the repair of the initial model and trained with it",
    "[lasa]") {
  Demonstrations demos;
  if (!load_shape("GShape", demos)) return;
  const Demonstrations first4(demos.begin(), demos.begin() + 4);  // the train/test protocol
  TrainParameters paper = paper_field();
  paper.repair = false;
  CHECK_THROWS_WITH(train(first4, paper), Catch::Contains("plane points fail (c)"));
  const TrainingReport report = check_trains_and_converges(first4, paper_field()).report;
  CHECK(report.repair.rounds > 0);
  CHECK(report.repair.c.failed > 0);
  CHECK(report.initial_checks.c.failed == 0);
}

TEST_CASE("LASA CShape: the certificate the validation refutes is repaired by a validation round",
          "[lasa]") {
  Demonstrations demos;
  if (!load_shape("CShape", demos)) return;
  TrainParameters as_is = paper_field();
  as_is.validation_rounds = 0;  // the control: the model as the restarts left it
  const TrainingResult refuted = train(demos, as_is);
  CHECK_FALSE(refuted.report.certificate.holds);
  CHECK(refuted.report.certificate.b_new > 0);
  CHECK_THAT(refuted.report.certificate.reason, Catch::Contains("(b) fails at"));
  const TrainingReport repaired = check_trains_and_converges(demos, paper_field()).report;
  CHECK(repaired.validation.round == 1);
  CHECK(repaired.certificate.holds);
  CHECK(repaired.validation.seed != refuted.report.validation.seed);  // judged on fresh points
  CHECK(repaired.check_set.added >= refuted.report.certificate.b_new);
}

TEST_CASE("LASA BendedLine demos 1-4, smooth field: a band that holds a limit cycle is not shipped",
          "[lasa]") {
  // The train/test protocol of bmds benchmark (demos 1-4, every second sample). Merged at
  // w = 16, the band of 16 and of 32 lets a limit cycle form near the demos' start, which the
  // merges' check (the demos' sample period as Euler step) damps away.
  Demonstrations demos;
  if (!load_shape("BendedLine", demos)) return;
  Demonstrations train4;
  for (int j = 0; j < 4; ++j) {
    const Demonstration& d = demos[static_cast<size_t>(j)];
    Demonstration s = d;
    const Eigen::Index n = (d.pos.cols() + 1) / 2;
    s.pos.resize(d.pos.rows(), n);
    s.vel.resize(d.vel.rows(), d.vel.cols() > 0 ? n : 0);
    s.time.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      s.pos.col(i) = d.pos.col(2 * i);
      if (s.vel.cols() > 0) s.vel.col(i) = d.vel.col(2 * i);
      s.time[i] = d.time[2 * i];
    }
    train4.push_back(s);
  }
  const TrainingResult result = train(train4, TrainParameters{});  // the default field: smooth
  const nlohmann::json& band = result.model.report["band_selection"];
  INFO(band.dump(1));
  double refused = 0.0;
  for (const auto& c : band["candidates"]) {
    if (c.value("checked", false) && !c.value("certified", true) && c["g"]["failed"] == 0)
      refused = c["band_width"].get<double>();
  }
  REQUIRE(refused > 0.0);  // a width that passed (g) and failed the dense convergence check
  CHECK(result.model.report["certificate"]["holds"].get<bool>());

  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const Demonstration& d : train4) {
    lo = lo.cwiseMin(d.pos.rowwise().minCoeff());
    hi = hi.cwiseMax(d.pos.rowwise().maxCoeff());
  }
  const Eigen::Vector2d centre = 0.5 * (lo + hi), half = 0.75 * (hi - lo);
  const auto starts = bmds::test::grid_starts(centre - half, centre + half, 32);
  const double radius = 0.01 * (hi - lo).norm();
  const auto shipped = bmds::test::rollouts(result.model, starts, radius, 0.005, 120.0);
  CHECK(shipped.converged == shipped.starts);
  bmds::model::ModelFile control = result.model;  // the control: the refused width
  control.field.band_width = refused;
  const auto cycling = bmds::test::rollouts(control, starts, radius, 0.005, 120.0);
  CHECK(cycling.converged < cycling.starts);
}

TEST_CASE("LASA NShape demos 1-4: every start reaches the target within the verifier's time",
          "[lasa]") {
  // The model trained with 20 demo durations to arrive has a near-equilibrium near the demos'
  // start: a trajectory crawls past it in 100 s and the trainer counted it as converging, where
  // bmds verify (60 s) finds a spurious attractor.
  Demonstrations demos;
  if (!load_shape("NShape", demos)) return;
  const Demonstrations first4(demos.begin(), demos.begin() + 4);
  const auto verified = [](const bmds::model::ModelFile& model) {
    bmds::evaluation::VerifyOptions o;
    o.box = bmds::evaluation::enlarge(bmds::evaluation::model_box(model), 0.5);
    o.target = model.target;
    o.dt_s = bmds::evaluation::default_verify_dt(model);
    o.time_limit_s = 60.0;  // bmds verify's
    return bmds::evaluation::verify(bmds::evaluation::BmModel(model), o);
  };
  const bmds::evaluation::VerifyReport shipped = verified(train(first4, TrainParameters{}).model);
  INFO(shipped.converged() << " of " << shipped.total() << " starts converge");
  CHECK(shipped.passed());
  TrainParameters patient;  // the control
  patient.convergence_time = 20.0;
  CHECK_FALSE(verified(train(first4, patient).model).passed());
}
