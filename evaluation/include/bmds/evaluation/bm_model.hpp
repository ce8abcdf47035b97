// A trained BM model (the `bmds-model` file) as a MotionModel: Eq. 10 through the runtime's
// bmds::evaluate over the packed view, i.e. the arithmetic the generated header runs.
#pragma once

#include "bmds/evaluation/motion_model.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"

namespace bmds::evaluation {

class BmModel final : public MotionModel {
 public:
  explicit BmModel(const model::ModelFile& model);

  std::string name() const override { return "BM"; }
  int dim() const override { return packed_.dim; }
  /// Means (2d) and covariances (2d(2d+1)/2) of the K Gaussians, plus the target and delta.
  int num_parameters() const override;
  int size() const override { return packed_.num_gaussians; }
  Eigen::VectorXd velocity(const Eigen::VectorXd& xi) const override;
  /// xi in the domain D of Eq. 4.
  bool in_domain(const Eigen::VectorXd& xi) const;
  const model::ModelFile& file() const { return file_; }

 private:
  model::ModelFile file_;
  model::PackedModel packed_;
};

}  // namespace bmds::evaluation
