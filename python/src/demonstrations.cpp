// bmds.Demonstration and the loaders: the trainer's own readers and checks (load_demonstrations,
// check_demonstrations), so Python sees the files and the messages `bmds train` sees. Arrays
// are samples x dimensions (rows are states), as numpy users expect; the trainer's d x S
// layout stays inside.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/trainer/example_demonstrations.hpp"
#include "bmds/trainer/load_demonstrations.hpp"

namespace bmds::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A (rows x cols) array as a cols x rows matrix (S x d in, d x S out).
Eigen::MatrixXd transposed(const Array& a, const std::string& source, const std::string& field,
                           py::ssize_t rows, py::ssize_t cols) {
  if (a.ndim() != 2 || a.shape(0) != rows || (cols >= 0 && a.shape(1) != cols)) {
    throw model::InputError(source, 0, field,
                            "expected an array of shape (" + std::to_string(rows) + ", " +
                                (cols >= 0 ? std::to_string(cols) : std::string("d")) + ")");
  }
  const auto v = a.unchecked<2>();
  Eigen::MatrixXd m(a.shape(1), a.shape(0));
  for (py::ssize_t s = 0; s < a.shape(0); ++s) {
    for (py::ssize_t i = 0; i < a.shape(1); ++i) m(i, s) = v(s, i);
  }
  return m;
}

trainer::Demonstration make_demonstration(const Array& pos, const std::optional<Array>& t,
                                          const std::optional<Array>& vel, std::optional<double> dt,
                                          std::string source) {
  if (source.empty()) source = "Demonstration";
  if (pos.ndim() != 2 || pos.shape(1) < 1 || pos.shape(1) > trainer::kMaxInputDim) {
    throw model::InputError(source, 0, "pos",
                            "expected an array of shape (samples, d) with 1 <= d <= " +
                                std::to_string(trainer::kMaxInputDim));
  }
  const py::ssize_t samples = pos.shape(0);
  trainer::Demonstration demo;
  demo.source = source;
  demo.pos = transposed(pos, source, "pos", samples, pos.shape(1));
  if (vel) demo.vel = transposed(*vel, source, "vel", samples, pos.shape(1));
  if (t.has_value() == dt.has_value()) {
    throw model::InputError(source, 0, "t", "give the time stamps t or the sample period dt");
  }
  if (t) {
    if (t->ndim() != 1 || t->shape(0) != samples) {
      throw model::InputError(source, 0, "t",
                              "expected " + std::to_string(samples) + " time stamps [s]");
    }
    demo.time = Eigen::Map<const Eigen::VectorXd>(t->data(), samples);
  } else {
    if (!(std::isfinite(*dt) && *dt > 0.0)) {
      throw model::InputError(source, 0, "dt", "must be a finite number > 0 [s]");
    }
    demo.time = Eigen::VectorXd::LinSpaced(samples, 0.0, *dt * static_cast<double>(samples - 1));
  }
  trainer::check_demonstrations({demo}, trainer::LoadOptions{});
  return demo;
}

py::array_t<double> rows_of(const Eigen::MatrixXd& m) {  // d x S -> (S, d)
  py::array_t<double> out({m.cols(), m.rows()});
  auto o = out.mutable_unchecked<2>();
  for (Eigen::Index s = 0; s < m.cols(); ++s) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) o(s, i) = m(i, s);
  }
  return out;
}

trainer::LoadOptions load_options(std::optional<double> dt, double end_tolerance) {
  trainer::LoadOptions options;
  options.dt = dt;
  options.end_tolerance_rel = end_tolerance;
  return options;
}

}  // namespace

void add_demonstrations(py::module_& m) {
  py::class_<trainer::Demonstration>(
      m, "Demonstration",
      "One demonstration: positions pos (samples x d), time stamps t [s] (or a sample period "
      "dt), optional velocities vel (samples x d). Checked as `bmds train` checks its input.")
      .def(py::init(&make_demonstration), py::arg("pos"), py::arg("t") = py::none(),
           py::arg("vel") = py::none(), py::arg("dt") = py::none(), py::arg("source") = "")
      .def_property_readonly(
          "pos", [](const trainer::Demonstration& d) { return rows_of(d.pos); },
          "positions, samples x d")
      .def_property_readonly(
          "vel",
          [](const trainer::Demonstration& d) -> py::object {
            if (d.vel.size() == 0) return py::none();
            return rows_of(d.vel);
          },
          "velocities, samples x d, or None (then the trainer differentiates pos)")
      .def_property_readonly(
          "t", [](const trainer::Demonstration& d) { return Eigen::VectorXd(d.time); },
          "time stamps [s]")
      .def_readonly("source", &trainer::Demonstration::source, "where it came from")
      .def("__repr__", [](const trainer::Demonstration& d) {
        return "<bmds.Demonstration " + d.source + ": " + std::to_string(d.pos.cols()) +
               " samples, d = " + std::to_string(d.pos.rows()) + ">";
      });

  m.def(
      "load_lasa",
      [](const std::string& path) {
        if (path.size() < 4 || path.compare(path.size() - 4, 4, ".mat") != 0) {
          throw model::InputError(path, 0, "", "expected a LASA .mat file");
        }
        return trainer::load_demonstrations({path}, trainer::LoadOptions{});
      },
      py::arg("path"),
      "The demonstrations of a LASA Handwriting Dataset .mat file (e.g. .../mat/Angle.mat).");
  m.def(
      "load_csv",
      [](const std::string& path, std::optional<double> dt, double end_tolerance) {
        return trainer::load_demonstrations({path}, load_options(dt, end_tolerance));
      },
      py::arg("path"), py::arg("dt") = py::none(), py::arg("end_tolerance") = 0.05,
      "The demonstrations of a CSV file (docs/input-formats.md); dt [s] for files without a t "
      "column; end points must agree within end_tolerance x the box diagonal.");
  m.def(
      "example_demos",
      [](std::uint64_t seed, int count) {
        return trainer::make_example_demonstrations(seed, count);
      },
      py::arg("seed") = 1, py::arg("count") = 5,
      "The bundled example (`bmds example`): noisy 2-D quarter spirals into the origin.");
}

}  // namespace bmds::python
