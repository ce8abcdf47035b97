// One kind of call (BMDS_BENCH_KIND: 1 evaluate, 2 integrate_step, 3 evaluate_gmr) for every
// benchmarked model, compiled with the flags of one user build (BMDS_BENCH_BUILD). See
// user_controller.hpp.
#include "user_controller.hpp"

namespace bench {

#if BMDS_BENCH_KIND == 1
template <Build B, const auto& Model>
EvaluationOf<Model> evaluate(const StateOf<Model>& xi) noexcept {
  return bmds::evaluate(Model, xi);
}
#define BMDS_INSTANTIATE(model)                                                          \
  template EvaluationOf<model::kModel> evaluate<Build::BMDS_BENCH_BUILD, model::kModel>( \
      const StateOf<model::kModel>&) noexcept;
#elif BMDS_BENCH_KIND == 2
template <Build B, const auto& Model>
StepOf<Model> integrate_step(const StateOf<Model>& xi) noexcept {
  using Scalar = typename ViewOf<Model>::Scalar;
  return bmds::integrate_step(Model, xi, Scalar(0.001), Scalar(0.5));
}
#define BMDS_INSTANTIATE(model)                                                          \
  template StepOf<model::kModel> integrate_step<Build::BMDS_BENCH_BUILD, model::kModel>( \
      const StateOf<model::kModel>&) noexcept;
#elif BMDS_BENCH_KIND == 3
template <Build B, const auto& Model>
EvaluationOf<Model> evaluate_gmr(const StateOf<Model>& xi) noexcept {
  return bmds::evaluate_gmr(Model, xi);
}
#define BMDS_INSTANTIATE(model)                                                              \
  template EvaluationOf<model::kModel> evaluate_gmr<Build::BMDS_BENCH_BUILD, model::kModel>( \
      const StateOf<model::kModel>&) noexcept;
#else
#error "BMDS_BENCH_KIND must be 1, 2 or 3"
#endif

BMDS_INSTANTIATE(chain2)
BMDS_INSTANTIATE(chain2f)
BMDS_INSTANTIATE(chain6)
BMDS_INSTANTIATE(chain6f)
#ifdef BMDS_BENCH_USER_MODEL
BMDS_INSTANTIATE(user)
BMDS_INSTANTIATE(userf)
#endif

}  // namespace bench
