#include "bmds/evaluation/bm_model.hpp"

#include "bmds/runtime/evaluate.hpp"

namespace bmds::evaluation {
namespace {

StateVector<double, Eigen::Dynamic> to_state(const Eigen::VectorXd& xi) {
  StateVector<double, Eigen::Dynamic> state(xi.size());
  for (Eigen::Index i = 0; i < xi.size(); ++i) state[i] = xi[i];
  return state;
}

}  // namespace

BmModel::BmModel(const model::ModelFile& model) : file_(model), packed_(model::pack_model(model)) {}

int BmModel::num_parameters() const {
  const int dd = 2 * dim();
  return size() * (dd + dd * (dd + 1) / 2) + dim() + 1;
}

Eigen::VectorXd BmModel::velocity(const Eigen::VectorXd& xi) const {
  const auto eval = evaluate(packed_.view(), to_state(xi));
  Eigen::VectorXd out(dim());
  for (int i = 0; i < dim(); ++i) out[i] = eval.velocity[i];
  return out;
}

bool BmModel::in_domain(const Eigen::VectorXd& xi) const {
  return evaluate(packed_.view(), to_state(xi)).in_domain;
}

}  // namespace bmds::evaluation
