// Zero heap allocations in 10^5 evaluations, integration steps and Stepper steps: global
// operator new and malloc are counted (Eigen's test/nomalloc.cpp idea), with a positive control
// that must trip the counter.
#include <catch2/catch.hpp>
#include <cstdlib>
#include <vector>

#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/stepper.hpp"
#include "chain_d2_k8_double.hpp"
#include "chain_d6_k15_float.hpp"

#include "support/allocation_counter.hpp"

namespace {

struct Counting {
  Counting() { bmds::test::start_counting_allocations(); }
  ~Counting() { bmds::test::stop_counting_allocations(); }
  long count() const { return bmds::test::counted_allocations(); }
};

const bool kCountsMalloc = bmds::test::counts_malloc();

}  // namespace

TEST_CASE("the counter trips on allocations (positive control)") {
  {
    Counting c;
    static double* volatile sink;  // volatile: the compiler may not elide the new/delete pair
    sink = new double(1.0);
    delete sink;
    CHECK(c.count() >= 1);
  }
  {
    Counting c;
    std::vector<double> v(100, 1.0);
    CHECK(c.count() >= 1);
    CHECK(v[99] == 1.0);
  }
  if (kCountsMalloc) {  // Eigen allocates with malloc, which only non-ASan builds count
    Counting c;
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(8, 8);
    CHECK(c.count() >= 1);
    CHECK(m(7, 7) == 1.0);
  }
  if (kCountsMalloc) {
    Counting c;
    void* volatile p = std::malloc(64);
    std::free(p);
    CHECK(c.count() >= 1);
  }
}

TEST_CASE("10^5 evaluations, integration steps and Stepper steps allocate nothing") {
  // Set-up may allocate (configure); the loop may not (step).
  const auto model =
      bmds::model::read_model_file(std::string(BMDS_TEST_DATA_DIR) + "/chain_d2_k8.json");
  const auto packed = bmds::model::pack_model(model);
  const auto trainer_view = packed.view();
  bmds::StepperConfig<float> config;
  config.max_speed_per_s = 0.5f;
  bmds::Stepper<chain6f::View> stepper(chain6f::kModel, config);
  chain6f::State xf;
  for (int i = 0; i < 6; ++i) xf[i] = chain6f::kTarget[i] + chain6f::kMuX[14 * 6 + i];
  stepper.reset(xf, 0);

  double checksum = 0;
  long allocations;
  {
    Counting c;
    chain2::State xi(chain2::kTarget[0] + 0.7, chain2::kTarget[1] + 0.3);
    bmds::StateVector<double, Eigen::Dynamic> xd;
    xd.setZero(bmds::kMaxDim);  // the whole fixed-capacity buffer initialized, then d = 2
    xd.conservativeResize(2);
    for (int n = 0; n < 100000; ++n) {
      const auto e = chain2::evaluate(xi);
      const auto s = chain2::integrate_step(xi, 1e-3, 0.5);
      xi = s.next;
      if (n % 1000 == 0) xi[0] += 0.2;  // keep visiting the whole chain
      xd[0] = xi[0];
      xd[1] = xi[1];
      const auto r = bmds::evaluate(trainer_view, xd);
      const auto g = bmds::evaluate_gmr(chain2::kModel, xi);
      const auto out = stepper.step(1000 * (n + 1), xf);
      xf = out.setpoint;
      checksum += e.velocity[0] + r.velocity[1] + g.velocity[0] + static_cast<double>(xf[0]);
    }
    allocations = c.count();
  }
  CHECK(allocations == 0);
  CHECK(std::isfinite(checksum));
}
