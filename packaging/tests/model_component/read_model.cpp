// Reads the model file named on the command line and prints K, d and f at the target.
#include <cstdio>
#include <exception>

#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/runtime/evaluate.hpp"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  try {
    const bmds::model::ModelFile file = bmds::model::read_model_file(argv[1]);
    const bmds::model::PackedModel packed = bmds::model::pack_model(file);
    bmds::StateVector<double, Eigen::Dynamic> xi(file.dim);
    for (int i = 0; i < file.dim; ++i) xi[i] = file.target[i];
    const auto e = bmds::evaluate(packed.view(), xi);
    std::printf("K = %d, d = %d, |f(target)| = %g, in D: %d\n", packed.num_gaussians, file.dim,
                e.velocity.norm(), e.in_domain ? 1 : 0);
    return 0;
  } catch (const std::exception& e) {
    std::printf("error: %s\n", e.what());
    return 2;
  }
}
