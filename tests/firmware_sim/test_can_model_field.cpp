// The controller driven by a BM model view (Eq. 10 through bmds::evaluate) rather than an
// analytic field: a one-Gaussian model whose region dynamics are A = -1.5 I reproduces the
// linear attractor bit for bit on the bus, and a NaN state is refused by the evaluator.
#include <catch2/catch.hpp>
#include <cmath>

#include "katana_rig_fixture.hpp"

using namespace bmds::fw;
using namespace bmds::fw::test;

namespace {

constexpr int kD = katana::kJoints;
using View = bmds::ModelView<double, kD, 1>;

struct OneGaussian {
  double target[kD], mu[kD] = {}, inv_chol[kD * kD] = {}, log_norm[1], a[kD * kD] = {}, b[kD] = {},
                     normal[kD] = {}, slope[1] = {};
  int parent[1] = {-1}, first_child[1] = {-1}, next_sibling[1] = {-1};
  View view() const {
    return View{kD,
                1,
                target,
                mu,
                inv_chol,
                log_norm,
                a,
                b,
                normal,
                -1e300,  // D: everywhere
                parent,
                first_child,
                next_sibling,
                bmds::FieldForm::kPaper,
                0.0,
                slope,
                0.0};
  }
  OneGaussian() {
    for (int i = 0; i < kD; ++i) {
      target[i] = kTarget[i];
      inv_chol[i * kD + i] = 1.0;
      a[i * kD + i] = -1.5;
    }
    normal[0] = 1.0;
    log_norm[0] = -0.5 * kD * std::log(2.0 * M_PI);
  }
};

}  // namespace

TEST_CASE("a model view drives the loop exactly like the equivalent linear field") {
  const OneGaussian model;
  const View view = model.view();
  ModelViewField<View> field;
  field.view = &view;
  auto with_model = make_rig(field, 3, 200000);
  auto with_linear = make_rig(attractor(kTarget, 1.5), 3, 200000);
  with_model->run_until(3000000);
  with_linear->run_until(3000000);
  REQUIRE(with_model->controller().fault().reason == ControllerFault::kNone);
  REQUIRE(with_model->trace()->to_candump("vcan0") == with_linear->trace()->to_candump("vcan0"));
  REQUIRE(max_error(*with_model) < 0.02);

  double q[kD] = {0.1, 0.2, 0.3, 0.4, 0.5, std::nan("")}, q_dot[kD];
  REQUIRE_FALSE(field(q, q_dot));  // the evaluator's kNonFiniteState reaches the controller
}
