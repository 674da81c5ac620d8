#pragma once
// Shared pieces of the Python module: conversions, the Python-callable controller, the
// controller a `policy=` argument names, Ctrl-C during long calls.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <vector>

#include "biped/control/controller.h"
#include "biped/io/json.h"
#include "biped/learn/q_table.h"
#include "biped/model/biped_model.h"

namespace py = pybind11;

namespace biped::python {

// A model with the file it came from (what result JSON names as "model").
struct Model {
  BipedModel m;
  std::string source = "model";
};

// A JSON value as Python data, through Python's own json.loads of the library's writer:
// the same dict `json.loads` gives for the file the CLI writes.
py::object toPython(const io::Json& j);

py::array_t<double> array(const double* v, size_t n);
State4 toState(py::handle h, const char* what);
// A torque from a Python number (ankle) or a sequence of 1 or 2 numbers.
Torque2 toTorque(py::handle h, const char* what);
// What a controller sees as a NumPy vector: (θ1, θ2, ω1, ω2, trunk mass).
py::array_t<double> observationArray(const Observation& o);
Observation toObservation(py::handle obs, double t);

// A Python callable f(obs) -> torque, or an object with act(obs) (and optionally
// reset()), as a Controller. Clones share the Python object (the GIL serializes them;
// batches with a Python controller run on one thread).
class PyController final : public Controller {
 public:
  explicit PyController(py::object fn, std::string label);
  Torque2 act(const Observation& obs) override;
  void reset() override;
  std::string name() const override { return label_; }
  std::unique_ptr<Controller> clone() const override;

 private:
  PyController(std::shared_ptr<py::object> obj, bool has_act, bool has_reset, std::string label)
      : obj_(std::move(obj)), has_act_(has_act), has_reset_(has_reset), label_(std::move(label)) {}
  std::shared_ptr<py::object> obj_;  // released with the GIL held
  bool has_act_ = false, has_reset_ = false;
  std::string label_;
};

// A trained policy or another library controller, usable from Python (act, reset) and as
// the `policy=` of every job.
struct PolicyObject {
  std::shared_ptr<const Controller> prototype;
  std::unique_ptr<Controller> live;  // act()'s own copy, with its internal state
  std::string name;                  // "q-policy", "lqr", ...
  std::string source;                // the file, or "" for one trained in this process
  std::shared_ptr<learn::Policy> policy;  // a Q-table policy (save, info); null for LQR
  double dt = 0.02;
};

// The controller `policy` names: a path of a policy.qtable file, "lqr", "none", a
// PolicyObject, or a Python callable / object with act(). `label` gets the name the
// result JSON uses (the path, "lqr", "python"...). `is_python` tells batches to use one thread.
std::unique_ptr<Controller> controllerFor(py::handle policy, const BipedModel& model, double dt,
                                          std::string* label, bool* is_python);

double defaultLqrMass(const BipedModel& m);

// A default data file (models/...): `rel` if it exists here, else this build's source
// tree, else the installed data directory.
std::string dataFile(const std::string& rel);

// Ctrl-C while the GIL is released: a SIGINT handler of our own for the call's duration
// (the main thread only); interruptionPoint() throws Interrupted, which reaches Python as
// KeyboardInterrupt. Nested guards keep the outer handler.
struct Interrupted : std::exception {
  const char* what() const noexcept override { return "interrupted"; }
};
class SigintGuard {
 public:
  SigintGuard();
  ~SigintGuard();
  SigintGuard(const SigintGuard&) = delete;
  SigintGuard& operator=(const SigintGuard&) = delete;
 private:
  bool installed_ = false;
  struct Saved;
  std::unique_ptr<Saved> saved_;
};
bool interrupted();
void interruptionPoint();  // throws Interrupted

void bindModel(py::module_& m);
void bindJobs(py::module_& m);
void bindEnv(py::module_& m);

}  // namespace biped::python
