#include "bmds/evaluation/lasa.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "bmds/model/input_error.hpp"
#include "bmds/trainer/load_demonstrations.hpp"

namespace bmds::evaluation {
namespace fs = std::filesystem;

std::optional<std::string> find_lasa_mat_dir(const std::string& given) {
  std::string named = given;
  for (const char* var : {"BMDS_LASA_DIR", "BMDS_LASA_DIR_DEFAULT"}) {
    if (!named.empty()) break;
    const char* value = std::getenv(var);
    if (value != nullptr) named = value;
  }
  if (named.empty()) return std::nullopt;
  const fs::path root(named);
  if (fs::is_directory(root / "mat")) return (root / "mat").string();
  if (fs::is_directory(root)) return root.string();
  return std::nullopt;
}

std::optional<std::string> find_lasa_shape(const std::string& shape, const std::string& given) {
  const auto dir = find_lasa_mat_dir(given);
  if (!dir) return std::nullopt;
  const fs::path file = fs::path(*dir) / (shape + ".mat");
  if (!fs::is_regular_file(file)) return std::nullopt;
  return file.string();
}

std::vector<std::string> list_lasa_shapes(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".mat") {
      out.push_back(entry.path().stem().string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

trainer::Demonstrations read_lasa_mat(const std::string& path) {
  trainer::Demonstrations demos = trainer::load_mat(path);
  for (const auto& demo : demos) {  // the baselines learn from the recorded velocities
    if (demo.vel.cols() != demo.pos.cols()) {
      throw model::InputError(path, 0, "vel", demo.source + ": needs recorded velocities");
    }
  }
  return demos;
}

trainer::Demonstrations subsample(const trainer::Demonstrations& demos, int step) {
  trainer::Demonstrations out;
  for (const auto& demo : demos) {
    trainer::Demonstration s;
    s.source = demo.source;
    const Eigen::Index n = (demo.pos.cols() + step - 1) / step;
    s.pos.resize(demo.pos.rows(), n);
    s.vel.resize(demo.vel.rows(), demo.vel.cols() > 0 ? n : 0);
    s.time.resize(demo.time.size() > 0 ? n : 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      s.pos.col(i) = demo.pos.col(i * step);
      if (demo.vel.cols() > 0) s.vel.col(i) = demo.vel.col(i * step);
      if (demo.time.size() > 0) s.time[i] = demo.time[i * step];
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace bmds::evaluation
