// Writes a hand-made fixture model: make_fixture_model chain|random DIM K SEED OUT.json
// (used once to produce tests/data/*.json; kept so that the fixtures can be re-derived).
#include <cstdlib>
#include <iostream>
#include <string>

#include "support/fixture_models.hpp"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: make_fixture_model chain|random DIM K SEED OUT.json\n";
    return 2;
  }
  const std::string kind = argv[1];
  const int dim = std::atoi(argv[2]), num_k = std::atoi(argv[3]);
  const auto seed = std::strtoull(argv[4], nullptr, 10);
  const auto model = kind == "chain" ? bmds::test::make_chain_model(dim, num_k, seed)
                                     : bmds::test::make_random_model(dim, num_k, seed);
  bmds::model::write_model_file(argv[5], model);
  return 0;
}
