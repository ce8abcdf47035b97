// A program that links bmds::codegen and nothing else: its shared-library dependencies are the
// code generator's own. The test codegen_links_no_matio reads them (readelf -d); the program is
// never run by the tests, but it works: codegen_link_probe MODEL prints the header's size.
#include <exception>
#include <iostream>

#include "bmds/codegen/generate_header.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/validate_model.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: codegen_link_probe MODEL\n";
    return 2;
  }
  try {
    const bmds::model::ModelFile model = bmds::model::read_model_file(argv[1]);
    bmds::model::validate_model(model, argv[1]);
    bmds::codegen::HeaderOptions options;
    options.name = "probe";
    std::cout << bmds::codegen::generate_header(model, options).size() << " bytes\n";
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  return 0;
}
