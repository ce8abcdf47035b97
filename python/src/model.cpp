// bmds.Model: a model file in memory, evaluated by the runtime's evaluator (bmds::evaluate,
// bmds::integrate_step over the packed view: the arithmetic of the generated header), written
// and read in the model file format, and turned into its header as `bmds codegen` does.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>

#include <cmath>
#include <string>

#include "bindings.hpp"
#include "bmds/codegen/checked_header.hpp"
#include "bmds/model/input_error.hpp"
#include "bmds/model/model_file.hpp"
#include "bmds/model/packed_model.hpp"
#include "bmds/model/printable.hpp"
#include "bmds/model/read_file.hpp"
#include "bmds/model/sha256.hpp"
#include "bmds/model/validate_model.hpp"
#include "bmds/runtime/integrate.hpp"
#include "model_handle.hpp"

namespace bmds::python {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

constexpr py::ssize_t kMaxRolloutSteps = 10'000'000;  // checked before the states are allocated

// The rows of X as states: X is (n, d), or (d,) for one state.
struct States {
  const double* data = nullptr;
  py::ssize_t count = 0;
  bool single = false;
};

States states_of(const Array& x, int dim) {
  States s;
  s.data = x.data();
  if (x.ndim() == 1 && x.shape(0) == dim) {
    s.count = 1;
    s.single = true;
  } else if (x.ndim() == 2 && x.shape(1) == dim) {
    s.count = x.shape(0);
  } else {
    throw model::InputError("X", 0, "",
                            "expected states as an array of shape (n, " + std::to_string(dim) +
                                ") or (" + std::to_string(dim) + ",)");
  }
  return s;
}

model::PackedState state_at(const States& s, py::ssize_t row, int dim) {
  model::PackedState xi(dim);
  for (int i = 0; i < dim; ++i) xi[i] = s.data[row * dim + i];
  return xi;
}

// The runtime refused a state (it gives a zero velocity then; Python gets an exception).
// `where`: "row 3" of X, or "step 3" of a roll-out; `overflow`: what a kNonFiniteResult means.
[[noreturn]] void refused(const char* what, const std::string& where, bmds::Status status,
                          const char* overflow) {
  const std::string problem =
      status == bmds::Status::kNonFiniteState ? " holds a NaN or an infinity" : overflow;
  throw model::InputError(what, 0, "", where + problem);
}

// Eq. 10 at every row of X: velocities (same shape as X), regions and D membership.
py::tuple evaluate(const ModelHandle& h, const Array& x) {
  const int d = h.file.dim;
  const States s = states_of(x, d);
  py::array_t<double> velocity(s.single ? std::vector<py::ssize_t>{d}
                                        : std::vector<py::ssize_t>{s.count, d});
  py::array_t<int> region(s.count);
  py::array_t<bool> in_domain(s.count);
  double* v = velocity.mutable_data();
  int* r = region.mutable_data();
  bool* in = in_domain.mutable_data();
  const model::PackedView view = h.packed.view();
  py::ssize_t bad_row = -1;
  bmds::Status bad_status = bmds::Status::kOk;
  {
    py::gil_scoped_release release;
    for (py::ssize_t n = 0; n < s.count && bad_row < 0; ++n) {
      const auto e = bmds::evaluate(view, state_at(s, n, d));
      if (e.status != bmds::Status::kOk) {
        bad_row = n;
        bad_status = e.status;
      }
      for (int i = 0; i < d; ++i) v[n * d + i] = e.velocity[i];
      r[n] = e.region;
      in[n] = e.in_domain;
    }
  }
  if (bad_row >= 0)
    refused("X", "row " + std::to_string(bad_row), bad_status,
            ": f is not finite there (a state far beyond the model)");
  if (s.single) return py::make_tuple(velocity, r[0], in[0]);
  return py::make_tuple(velocity, region, in_domain);
}

// Explicit Euler (integrate_step) from x0 for `steps` steps of dt: (steps + 1, d) states.
py::array_t<double> rollout(const ModelHandle& h, const Array& x0, double dt, py::ssize_t steps,
                            double max_speed) {
  const int d = h.file.dim;
  const States s = states_of(x0, d);
  if (!s.single) throw model::InputError("x0", 0, "", "expected one state of d numbers");
  if (!(std::isfinite(dt) && dt > 0.0)) {
    throw model::InputError("dt", 0, "", "must be a finite number > 0 [s]");
  }
  if (steps < 0 || steps > kMaxRolloutSteps) {
    throw model::InputError("steps", 0, "",
                            "must be between 0 and " + std::to_string(kMaxRolloutSteps));
  }
  if (!(std::isfinite(max_speed) && max_speed >= 0.0)) {
    throw model::InputError("max_speed", 0, "", "must be a finite number >= 0 (0: no limit)");
  }
  py::array_t<double> out({steps + 1, static_cast<py::ssize_t>(d)});
  double* o = out.mutable_data();
  model::PackedState xi = state_at(s, 0, d);
  const model::PackedView view = h.packed.view();
  py::ssize_t bad_step = -1;
  bmds::Status bad_status = bmds::Status::kOk;
  {
    py::gil_scoped_release release;
    for (py::ssize_t n = 0; n <= steps && bad_step < 0; ++n) {
      for (int i = 0; i < d; ++i) o[n * d + i] = xi[i];
      if (n == steps) break;
      const auto step = bmds::integrate_step(view, xi, dt, max_speed);
      if (step.evaluation.status != bmds::Status::kOk) {
        bad_step = n;
        bad_status = step.evaluation.status;
      }
      xi = step.next;
    }
  }
  if (bad_step >= 0)
    refused("rollout", "step " + std::to_string(bad_step), bad_status,
            ": f or the next state is not finite (a state far beyond the model, or dt too long)");
  return out;
}

std::string codegen(const ModelHandle& h, const std::string& name, const std::string& scalar,
                    int check_samples, bool strict, bool allow_uncertified) {
  if (const auto problem = codegen::model_name_problem(name)) {
    throw model::InputError(
        "name", 0, "", model::printable(name) + " cannot name the model's namespace: " + *problem);
  }
  if (scalar != "double" && scalar != "float") {
    throw model::InputError("scalar", 0, "", "'" + scalar + "' is neither double nor float");
  }
  if (check_samples < 0) throw model::InputError("check_samples", 0, "", "must be >= 0");
  model::ValidationOptions validation;
  validation.samples_per_gaussian = check_samples;
  validation.strict = strict;
  validation.require_certificate = !allow_uncertified;
  codegen::HeaderOptions options;
  options.name = name;
  options.scalar = scalar == "float" ? codegen::ScalarType::kFloat : codegen::ScalarType::kDouble;
  options.model_sha256 = model::Sha256::hex(h.text);
  codegen::CheckedHeader checked;
  {
    py::gil_scoped_release release;
    checked = codegen::generate_checked_header(h.file, h.origin, options, validation,
                                               "allow_uncertified=True");
  }
  if (!checked.report.certificate_problem.empty()) {
    const std::string warning = h.origin + ": " + checked.report.certificate_problem +
                                " (the header is returned because of allow_uncertified=True)";
    py::module_::import("warnings").attr("warn")(warning);
  } else if (!checked.report.sampled_summary.empty()) {
    const std::string warning = h.origin + ": " + checked.report.sampled_summary +
                                " (the header is returned; strict=True refuses such a model)";
    py::module_::import("warnings").attr("warn")(warning);
  }
  return checked.text;
}

}  // namespace

ModelHandle::ModelHandle(model::ModelFile model, std::string bytes, std::string where)
    : file(std::move(model)), text(std::move(bytes)), origin(std::move(where)) {
  model::ValidationOptions structure;  // the structural checks only; codegen samples
  structure.samples_per_gaussian = 0;
  structure.require_certificate = false;
  model::validate_model(file, origin, structure);
  packed = model::pack_model(file);
}

ModelHandle ModelHandle::load(const std::string& path) {
  std::string bytes = model::read_file(path, model::kMaxModelFileBytes);
  model::ModelFile file = model::parse_model_file(bytes, path);
  return ModelHandle(std::move(file), std::move(bytes), path);
}

void add_model(py::module_& m) {
  py::class_<ModelHandle>(
      m, "Model", "A trained BM model (the bmds-model file), evaluated by the runtime's evaluator.")
      .def_static("load", &ModelHandle::load, py::arg("path"),
                  "Reads a model file (written by `bmds train` or Model.save).")
      .def(
          "save",
          [](ModelHandle& h, const std::string& path) {
            model::write_model_file(path, h.file);
            h.text = model::model_file_text(h.file);
            h.origin = path;
          },
          py::arg("path"), "Writes the model file (atomically), as `bmds train -o` does.")
      .def_property_readonly("dim", [](const ModelHandle& h) { return h.file.dim; })
      .def_property_readonly("num_gaussians",
                             [](const ModelHandle& h) { return h.packed.num_gaussians; })
      .def_property_readonly("target",
                             [](const ModelHandle& h) { return Eigen::VectorXd(h.file.target); })
      .def_property_readonly("alpha", [](const ModelHandle& h) { return h.file.alpha; })
      .def_property_readonly("delta", [](const ModelHandle& h) { return h.file.delta; })
      .def_property_readonly(
          "report", [](const ModelHandle& h) { return to_python(h.file.report.dump()); },
          "the training report, as in the model file")
      .def_property_readonly(
          "parameters", [](const ModelHandle& h) { return to_python(h.file.parameters.dump()); })
      .def_property_readonly(
          "text", [](const ModelHandle& h) { return h.text; },
          "the model file's text (what save writes)")
      .def("evaluate", &evaluate, py::arg("X"),
           "Eq. 10 at each row of X (n x d, or one state of d): (velocities, regions, in_D); "
           "region k in 1..K, 0 outside D.")
      .def(
          "velocity",
          [](const ModelHandle& h, const Array& x) { return py::object(evaluate(h, x)[0]); },
          py::arg("X"), "xi_dot = f(xi) (Eq. 10) at each row of X (n x d, or one state of d).")
      .def("rollout", &rollout, py::arg("x0"), py::arg("dt"), py::arg("steps"),
           py::arg("max_speed") = 0.0,
           "Explicit Euler from x0 (integrate_step, as the Stepper does): (steps + 1) x d "
           "states; |f| limited to max_speed when > 0.")
      .def("codegen", &codegen, py::arg("name"), py::arg("scalar") = "double",
           py::arg("check_samples") = 200, py::arg("strict") = false,
           py::arg("allow_uncertified") = false,
           "The constexpr C++17 header `bmds codegen --name NAME --scalar SCALAR` writes.")
      .def("__repr__", [](const ModelHandle& h) {
        return "<bmds.Model " + h.origin + ": d = " + std::to_string(h.file.dim) +
               ", K = " + std::to_string(h.packed.num_gaussians) + ">";
      });
}

}  // namespace bmds::python
