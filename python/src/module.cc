// The _biped extension module: the library's models, plants and jobs for Python
// (python/biped/__init__.py re-exports them), plus the shared helpers of common.h.
#include <signal.h>
#include <sys/stat.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#include "biped/control/lqr.h"
#include "biped/core/error.h"
#include "biped/core/random.h"
#include "biped/learn/q_policy.h"
#include "common.h"

namespace biped::python {

namespace {
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_guards{0};
std::thread::id g_main_thread;
extern "C" void onSigint(int) { g_interrupted = true; }
}  // namespace

struct SigintGuard::Saved {
  struct sigaction old {};
};

SigintGuard::SigintGuard() {
  // A Ctrl-C that came before the guard (Python's handler saw it) stops the call here.
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  if (std::this_thread::get_id() != g_main_thread || g_guards.fetch_add(1) != 0) {
    if (std::this_thread::get_id() == g_main_thread) g_guards.fetch_sub(1);
    return;
  }
  g_interrupted = false;
  saved_ = std::make_unique<Saved>();
  struct sigaction sa {};
  sa.sa_handler = onSigint;
  sigemptyset(&sa.sa_mask);
  installed_ = sigaction(SIGINT, &sa, &saved_->old) == 0;
  if (!installed_) g_guards.fetch_sub(1);
}

SigintGuard::~SigintGuard() {
  if (!installed_) return;
  sigaction(SIGINT, &saved_->old, nullptr);
  g_guards.fetch_sub(1);
}

bool interrupted() { return g_interrupted.load(std::memory_order_relaxed); }
void interruptionPoint() {
  if (interrupted()) throw Interrupted();
}

py::object toPython(const io::Json& j) {
  // Leaked on purpose: a static py::object would be released after the interpreter ends.
  static py::object* loads = new py::object(py::module_::import("json").attr("loads"));
  return (*loads)(j.dump(0));
}

py::array_t<double> array(const double* v, size_t n) {
  py::array_t<double> a(static_cast<py::ssize_t>(n));
  auto w = a.mutable_unchecked<1>();
  for (size_t i = 0; i < n; ++i) w(static_cast<py::ssize_t>(i)) = v[i];
  return a;
}

State4 toState(py::handle h, const char* what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a || a.ndim() != 1 || a.shape(0) != 4)
    throw InputError(std::string(what) + ": expected 4 numbers (theta1, theta2, omega1, omega2)");
  return State4(a.at(0), a.at(1), a.at(2), a.at(3));
}

Torque2 toTorque(py::handle h, const char* what) {
  if (PyFloat_Check(h.ptr()) || PyLong_Check(h.ptr())) return Torque2(h.cast<double>(), 0.0);
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(h);
  if (!a) throw InputError(std::string(what) + ": expected a torque (a number, or 1 or 2 numbers)");
  if (a.ndim() == 0) return Torque2(*a.data(), 0.0);
  if (a.ndim() == 1 && a.shape(0) == 1) return Torque2(a.at(0), 0.0);
  if (a.ndim() == 1 && a.shape(0) == 2) return Torque2(a.at(0), a.at(1));
  throw InputError(std::string(what) + ": expected a torque (a number, or 1 or 2 numbers), got shape with " +
                   std::to_string(a.size()) + " values");
}

py::array_t<double> observationArray(const Observation& o) {
  const double v[5] = {o.x[0], o.x[1], o.x[2], o.x[3], o.trunk_mass};
  return array(v, 5);
}

Observation toObservation(py::handle obs, double t) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obs);
  if (!a || a.ndim() != 1 || a.shape(0) != 5)
    throw InputError("observation: expected 5 numbers (theta1, theta2, omega1, omega2, trunk_mass)");
  Observation o;
  o.t = t;
  o.x = State4(a.at(0), a.at(1), a.at(2), a.at(3));
  o.trunk_mass = a.at(4);
  return o;
}

PyController::PyController(py::object fn, std::string label) : label_(std::move(label)) {
  has_act_ = py::hasattr(fn, "act");
  has_reset_ = py::hasattr(fn, "reset");
  if (!has_act_ && !PyCallable_Check(fn.ptr()))
    throw InputError("policy: expected a policy file, 'lqr', 'none', a biped.Policy, a callable obs -> torque "
                     "or an object with act(obs)");
  obj_ = std::shared_ptr<py::object>(new py::object(std::move(fn)), [](py::object* o) {
    py::gil_scoped_acquire gil;
    delete o;
  });
}

Torque2 PyController::act(const Observation& obs) {
  py::gil_scoped_acquire gil;
  py::object r = has_act_ ? obj_->attr("act")(observationArray(obs)) : (*obj_)(observationArray(obs));
  return toTorque(r, "policy: the controller's return value");
}

void PyController::reset() {
  if (!has_reset_) return;
  py::gil_scoped_acquire gil;
  obj_->attr("reset")();
}

std::unique_ptr<Controller> PyController::clone() const {
  return std::unique_ptr<Controller>(new PyController(obj_, has_act_, has_reset_, label_));
}

double defaultLqrMass(const BipedModel& m) {
  return 0.5 * (m.phase.trunk_mass_double_support + m.phase.trunk_mass_single_support);
}

std::string dataFile(const std::string& rel) {
  struct stat st {};
  if (::stat(rel.c_str(), &st) == 0) return rel;
  const char* dirs[] = {std::getenv("BIPED_DATA_DIR"), BIPED_SOURCE_DATA_DIR, BIPED_INSTALL_DATA_DIR};
  for (const char* dir : dirs) {
    if (!dir || !*dir) continue;
    const std::string p = std::string(dir) + "/" + rel;
    if (::stat(p.c_str(), &st) == 0) return p;
  }
  return rel;
}

std::unique_ptr<Controller> controllerFor(py::handle policy, const BipedModel& model, double dt,
                                          std::string* label, bool* is_python) {
  *is_python = false;
  if (py::isinstance<py::str>(policy) || py::hasattr(policy, "__fspath__")) {
    const std::string spec = py::str(py::module_::import("os").attr("fspath")(policy));
    *label = spec;
    if (spec == "none") return std::make_unique<ZeroController>();
    if (spec == "lqr") return std::make_unique<LqrController>(LqrController::design(model, defaultLqrMass(model), dt));
    struct stat st {};
    if (::stat(spec.c_str(), &st) != 0)
      throw InputError("unknown controller '" + spec + "' (expected none, lqr or the path of a policy.qtable file)");
    learn::Policy p = learn::readPolicy(spec);
    const learn::PolicyFit fit = learn::checkPolicyFit(p, spec, model, dt);
    if (!fit.refusal.empty()) throw InputError(fit.refusal);
    for (const auto& w : fit.warnings)
      PyErr_WarnEx(PyExc_UserWarning, ("biped: " + w).c_str(), 1);
    return learn::makePolicyController(p, spec, "q-policy");
  }
  if (py::isinstance<PolicyObject>(policy)) {
    const PolicyObject& po = policy.cast<const PolicyObject&>();
    *label = po.source.empty() ? po.name : po.source;
    if (po.policy) {
      const learn::PolicyFit fit = learn::checkPolicyFit(*po.policy, *label, model, dt);
      if (!fit.refusal.empty()) throw InputError(fit.refusal);
    }
    return po.prototype->clone();
  }
  *is_python = true;
  *label = "python";
  if (py::hasattr(policy, "name") && py::isinstance<py::str>(policy.attr("name")))
    *label = policy.attr("name").cast<std::string>();
  return std::make_unique<PyController>(py::reinterpret_borrow<py::object>(policy), *label);
}

}  // namespace biped::python

PYBIND11_MODULE(_biped, m) {
  using namespace biped::python;
  g_main_thread = std::this_thread::get_id();
  m.doc() = "biped: the stance-leg model, its plants, identification, training and benchmarks";
  // Leaked on purpose, as `loads` above.
  static auto* input_error = new py::exception<biped::InputError>(m, "InputError", PyExc_ValueError);
  static auto* sim_error = new py::exception<biped::SimulationError>(m, "SimulationError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Interrupted&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const biped::InputError& e) {
      (*input_error)(e.what());
    } catch (const biped::SimulationError& e) {
      (*sim_error)(e.what());
    }
  });

  py::class_<biped::Rng>(m, "Rng", "The library's deterministic random numbers (SplitMix64; no std:: distributions)")
      .def(py::init<uint64_t>(), py::arg("seed"))
      .def_static("stream", &biped::Rng::stream, py::arg("seed"), py::arg("purpose"), py::arg("index"))
      .def("next", &biped::Rng::next)
      .def("uniform", py::overload_cast<>(&biped::Rng::uniform), "Uniform in [0, 1)")
      .def("uniform", py::overload_cast<double, double>(&biped::Rng::uniform), py::arg("lo"), py::arg("hi"))
      .def("below", &biped::Rng::below, py::arg("n"), "Uniform integer in [0, n)")
      .def("normal", &biped::Rng::normal, "Standard normal");

  bindModel(m);
  bindJobs(m);
  bindEnv(m);
}
