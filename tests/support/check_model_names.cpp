// Prints every name of the file given (one per line) that the code generator would accept as
// a model name; exit 1 when there is one. Used by codegen_reserved_names_cover_this_compiler.
#include <fstream>
#include <iostream>
#include <string>

#include "bmds/codegen/model_name.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: check_model_names NAMES.txt\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "check_model_names: cannot open " << argv[1] << "\n";
    return 2;
  }
  int accepted = 0, read = 0;
  for (std::string name; std::getline(in, name);) {
    ++read;
    if (bmds::codegen::is_valid_model_name(name)) {
      std::cout << name << "\n";
      ++accepted;
    }
  }
  if (read == 0) {
    std::cerr << "check_model_names: no names in " << argv[1] << "\n";
    return 2;
  }
  return accepted == 0 ? 0 : 1;
}
