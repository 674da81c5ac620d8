// biped.Model (load, fields, set, save) and biped.Plant (reset, step, state,
// linearize), on the library's loadModel/forEachField/makePlant/linearize.
#include <Eigen/Core>

#include "biped/core/error.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/linearize.h"
#include "biped/plant/plant.h"
#include "common.h"

namespace biped::python {

namespace {

py::array_t<double> matrix(const double* colmajor, int rows, int cols) {
  py::array_t<double> a({rows, cols});
  auto w = a.mutable_unchecked<2>();
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) w(r, c) = colmajor[c * rows + r];
  return a;
}

struct PyPlant {
  std::unique_ptr<Plant> plant;
  Model model;
  std::string kind;
};

PlantOptions plantOptions(const std::string& integrator, double accuracy, double substep) {
  PlantOptions o;
  if (!integrator.empty()) o.integrator = integrator;
  if (accuracy > 0) o.accuracy = accuracy;
  if (substep > 0) o.substep = substep;
  o.validate("plant options");
  return o;
}

}  // namespace

void bindModel(py::module_& m) {
  py::class_<Model>(m, "Model", "A biped model (the model file's fields, by dotted path)")
      .def_static(
          "load",
          [](const std::string& path, const std::vector<std::string>& set) {
            return Model{loadModel(path, set), path};
          },
          py::arg("path"), py::arg("set") = std::vector<std::string>{},
          "Loads and validates a model file; `set` are PATH=VALUE overrides as in --set")
      .def_static(
          "parse",
          [](const std::string& text, const std::string& source, const std::vector<std::string>& set) {
            return Model{parseModel(text, source, set), source};
          },
          py::arg("text"), py::arg("source") = "model", py::arg("set") = std::vector<std::string>{})
      .def_property_readonly("source", [](const Model& x) { return x.source; })
      .def("__getitem__", [](const Model& x, const std::string& path) { return fieldValue(x.m, path); })
      .def("get", [](const Model& x, const std::string& path) { return fieldValue(x.m, path); }, py::arg("path"))
      .def(
          "set",
          [](Model& x, const std::string& path, double value) {
            BipedModel changed = x.m;
            double* v = findField(changed, path);
            if (!v) throw InputError(x.source + ": no model field '" + path + "'");
            *v = value;
            changed.validate(x.source);
            x.m = changed;
            return &x;
          },
          py::arg("path"), py::arg("value"), py::return_value_policy::reference_internal,
          "Sets a numeric field (validated: a value out of range raises InputError and leaves the model as it was)")
      .def("__setitem__", [](Model& x, const std::string& path, double value) {
        BipedModel changed = x.m;
        double* v = findField(changed, path);
        if (!v) throw InputError(x.source + ": no model field '" + path + "'");
        *v = value;
        changed.validate(x.source);
        x.m = changed;
      })
      .def(
          "with_set",
          [](const Model& x, const std::vector<std::string>& set) {
            return Model{parseModel(modelToYaml(x.m), x.source, set), x.source};
          },
          py::arg("set"), "A copy with PATH=VALUE overrides (any field, e.g. phase.schedule=time)")
      .def("fields",
           [](const Model& x) {
             py::dict d;
             forEachField(x.m, [&](const std::string& p, double v) { d[py::str(p)] = v; });
             return d;
           })
      .def("copy", [](const Model& x) { return x; })
      .def("to_yaml", [](const Model& x, const std::string& header) { return modelToYaml(x.m, header); },
           py::arg("header") = "")
      .def("save", [](const Model& x, const std::string& path, const std::string& header) {
             writeModel(path, x.m, header);
           }, py::arg("path"), py::arg("header") = "")
      .def("validate", [](const Model& x) { x.m.validate(x.source); })
      .def_property_readonly("hash", [](const Model& x) { return modelHashHex(x.m); })
      .def_property_readonly("initial_trunk_mass", [](const Model& x) { return x.m.initialTrunkMass(); })
      .def_property_readonly("control_dt", [](const Model& x) { return x.m.control_dt; })
      .def("__eq__", [](const Model& a, const Model& b) { return differingFields(a.m, b.m).empty(); })
      .def("differing_fields", [](const Model& a, const Model& b) { return differingFields(a.m, b.m); })
      .def("__repr__", [](const Model& x) { return "<biped.Model " + x.source + " " + modelHashHex(x.m) + ">"; });

  py::class_<PyPlant>(m, "Plant", "A plant: kind 'analytic' (the closed-form twin) or 'simbody' (the reference)")
      .def(py::init([](const Model& model, const std::string& kind, const std::string& integrator, double accuracy,
                       double substep) {
             auto p = std::make_unique<PyPlant>();
             p->plant = makePlant(plantKindFrom(kind, "Plant kind"), model.m, plantOptions(integrator, accuracy, substep));
             p->model = model;
             p->kind = kind;
             return p;
           }),
           py::arg("model"), py::arg("kind") = "analytic", py::arg("integrator") = "", py::arg("accuracy") = 0.0,
           py::arg("substep") = 0.0)
      .def(
          "reset",
          [](PyPlant& p, py::handle x, double t) {
            p.plant->reset(t, toState(x, "reset: x"));
            return array(p.plant->state().data(), 4);
          },
          py::arg("x"), py::arg("t") = 0.0, "Sets time and state (θ1, θ2, ω1, ω2); returns the state")
      .def(
          "step",
          [](PyPlant& p, py::handle tau, double dt) {
            const Torque2 u = toTorque(tau, "step: tau");
            Torque2 applied;
            {
              py::gil_scoped_release nogil;
              applied = p.plant->step(u, dt);
            }
            return array(applied.data(), 2);
          },
          py::arg("tau"), py::arg("dt"), "Holds torque tau (clamped at the limits) for dt s; returns the applied torque")
      .def_property_readonly("state", [](const PyPlant& p) { return array(p.plant->state().data(), 4); })
      .def_property_readonly("time", [](const PyPlant& p) { return p.plant->time(); })
      .def_property_readonly("trunk_mass", [](const PyPlant& p) { return p.plant->trunkMass(); })
      .def_property_readonly("energy", [](const PyPlant& p) { return p.plant->energy(); })
      .def_property_readonly("name", [](const PyPlant& p) { return p.plant->name(); })
      .def_property_readonly("model", [](const PyPlant& p) { return p.model; })
      .def("set_body_force", [](PyPlant& p, double f) { p.plant->setBodyForce(f); }, py::arg("fx"))
      .def(
          "derivative",
          [](const PyPlant& p, py::handle x, py::handle tau) {
            const State4 d = p.plant->derivative(toState(x, "derivative: x"), toTorque(tau, "derivative: tau"));
            return array(d.data(), 4);
          },
          py::arg("x"), py::arg("tau"))
      .def(
          "linearize",
          [](const PyPlant& p, py::object x0, py::object tau0, double dt) {
            const State4 x = x0.is_none() ? State4::Zero() : toState(x0, "linearize: x0");
            const Torque2 u = tau0.is_none() ? Torque2::Zero() : toTorque(tau0, "linearize: tau0");
            const LinearModel lin = linearize(*p.plant, x, u);
            py::dict d;
            d["A"] = matrix(lin.A.data(), 4, 4);
            d["B"] = matrix(lin.B.data(), 4, 2);
            if (dt > 0) {
              const DiscreteModel dm = discretizeZoh(lin, dt);
              d["Ad"] = matrix(dm.Ad.data(), 4, 4);
              d["Bd"] = matrix(dm.Bd.data(), 4, 2);
              d["dt"] = dt;
            }
            d["unstable_poles"] = unstablePoles(lin.A);
            return d;
          },
          py::arg("x0") = py::none(), py::arg("tau0") = py::none(), py::arg("dt") = 0.0,
          "dx/dt ≈ A (x − x0) + B (τ − τ0) by central differences at the current trunk mass; with dt > 0 "
          "also its zero-order-hold discretization Ad, Bd");
}

}  // namespace biped::python
