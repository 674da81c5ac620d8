// The jobs: simulate, record, identify, train, evaluate, scenario, robustness, and the
// policy objects they take and give. Each is the library call the CLI makes; results go
// through the same JSON writers (report/), so a dict here is the CLI's JSON file.
#include <cmath>

#include "biped/control/lqr.h"
#include "biped/control/trajectory.h"
#include "biped/identify/fit_parameters.h"
#include "biped/identify/identify.h"
#include "biped/identify/motion_log.h"
#include "biped/identify/prepared_log.h"
#include "biped/identify/recorder.h"
#include "biped/core/error.h"
#include "biped/io/csv.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/randomize.h"
#include "biped/learn/train_config.h"
#include "biped/learn/train_seeds.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"
#include "biped/report/evaluate_output.h"
#include "biped/report/scenario_output.h"
#include "biped/scenario/robustness.h"
#include "biped/scenario/runner.h"
#include "biped/scenario/scenario_spec.h"
#include "common.h"
#include "cli/identify_options.h"
#include "report/identify_output.h"

namespace biped::python {

namespace {

Model asModel(py::handle h) {
  if (py::isinstance<Model>(h)) return h.cast<Model>();
  if (py::isinstance<py::str>(h) || py::hasattr(h, "__fspath__")) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(h));
    return Model{loadModel(path), path};
  }
  throw InputError("model: expected a biped.Model or the path of a model file");
}

PlantOptions plantOptions(const std::string& integrator, double accuracy, double substep) {
  PlantOptions o;
  if (!integrator.empty()) o.integrator = integrator;
  if (accuracy > 0) o.accuracy = accuracy;
  if (substep > 0) o.substep = substep;
  o.validate("plant options");
  return o;
}

py::dict trajectoryDict(const Trajectory& tr) {
  py::dict d;
  const auto& cols = trajectoryColumns();
  for (size_t c = 0; c < cols.size(); ++c) {
    const std::vector<double> v = tr.column(static_cast<int>(c));
    d[py::str(cols[c])] = array(v.data(), v.size());
  }
  return d;
}

PolicyObject policyObject(std::unique_ptr<Controller> proto, std::string name, std::string source,
                          std::shared_ptr<learn::Policy> policy, double dt) {
  PolicyObject p;
  p.live = proto->clone();
  p.name = name.empty() ? proto->name() : std::move(name);
  p.prototype = std::move(proto);
  p.source = std::move(source);
  p.policy = std::move(policy);
  p.dt = dt;
  return p;
}

// The one-thread rule of Python controllers, and Ctrl-C between episodes and runs.
int threadsFor(bool is_python, int threads) { return is_python ? 1 : std::max(1, threads); }

// A controller that stops its run on Ctrl-C (checked at every control step), for the
// jobs without an episode hook; it passes everything else through unchanged.
class Interruptible final : public Controller {
 public:
  explicit Interruptible(std::unique_ptr<Controller> inner) : inner_(std::move(inner)) {}
  Torque2 act(const Observation& obs) override {
    interruptionPoint();
    return inner_->act(obs);
  }
  void reset() override { inner_->reset(); }
  std::string name() const override { return inner_->name(); }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Interruptible>(inner_->clone()); }

 private:
  std::unique_ptr<Controller> inner_;
};

struct TrainedPolicy : PolicyObject {
  std::vector<learn::ProgressRow> progress;
  std::vector<learn::CheckRow> checks;
};

py::object evaluate(py::handle model_h, py::handle policy, long episodes, long seed, double duration,
                    py::object dt_h, py::object initial_h, const std::string& plant, int threads,
                    const std::string& integrator, double accuracy) {
  const Model model = asModel(model_h);
  const double dt = dt_h.is_none() ? model.m.control_dt : dt_h.cast<double>();
  if (episodes < 1) throw InputError("episodes must be >= 1");
  if (!(duration >= dt)) throw InputError("duration must be at least one control period");
  std::string label;
  bool is_python = false;
  auto proto = controllerFor(policy, model.m, dt, &label, &is_python);
  learn::EvalSpec spec;
  spec.episodes = episodes;
  spec.seed = static_cast<uint64_t>(seed);
  spec.duration = duration;
  spec.dt = dt;
  if (initial_h.is_none()) spec.initial = State4::Constant(0.05);
  else if (PyFloat_Check(initial_h.ptr()) || PyLong_Check(initial_h.ptr())) spec.initial = State4::Constant(initial_h.cast<double>());
  else spec.initial = toState(initial_h, "initial");
  if ((spec.initial.array() < 0).any()) throw InputError("initial: ranges must be >= 0");
  spec.plant = plantKindFrom(plant, "plant");
  spec.plant_options = plantOptions(integrator, accuracy, 0.0);
  spec.threads = threadsFor(is_python, threads);
  spec.on_episode = [](long, long) { interruptionPoint(); };
  learn::EvalResult r;
  {
    SigintGuard guard;
    py::gil_scoped_release nogil;
    r = learn::evaluateController(model.m, *proto, spec);
  }
  interruptionPoint();  // a Ctrl-C during the last episode
  report::EvaluationInfo info;
  info.controller = label;
  info.model = model.source;
  info.model_hash = modelHashHex(model.m);
  info.trunk_mass = model.m.initialTrunkMass();
  return toPython(report::evaluationJson(r, spec, info));
}

py::object scenarioRun(py::handle model_h, const std::string& scenario_path, py::handle policy, int runs,
                       long seed, const std::string& plant, py::object plant_model_h, int threads,
                       const std::vector<std::string>& set, const std::string& integrator, double accuracy) {
  const Model model = asModel(model_h);
  const Model robot = plant_model_h.is_none() ? model : asModel(plant_model_h);
  const scenario::ScenarioSpec spec = scenario::loadScenario(scenario_path, set);
  const BipedModel plant_model = spec.plantModel(robot.m);
  const double dt = spec.dt ? *spec.dt : model.m.control_dt;
  if (runs < 0) throw InputError("runs must be >= 0");
  scenario::RunOptions opt;
  opt.plant_kind = plantKindFrom(plant, "plant");
  opt.plant_options = plantOptions(integrator, accuracy, 0.0);
  opt.on_run = [](long, long) { interruptionPoint(); };
  std::string label;
  bool is_python = false;
  auto proto = controllerFor(policy, model.m, dt, &label, &is_python);
  std::vector<scenario::RunResult> results;
  {
    SigintGuard guard;
    py::gil_scoped_release nogil;
    if (runs >= 1) {
      results = scenario::runBatch(spec, model.m, robot.m, *proto, runs, static_cast<uint64_t>(seed),
                                   threadsFor(is_python, threads), opt);
    } else {
      auto ctl = proto->clone();
      results.push_back(scenario::runScenario(spec, model.m, robot.m, *ctl, static_cast<uint64_t>(seed), false, opt));
    }
  }
  interruptionPoint();
  // What writeScenario puts in metrics.json, without the files.
  io::Json metrics = runs >= 1 ? report::batchJson(results, static_cast<uint64_t>(seed))
                               : report::metricsJson(results.front().metrics);
  metrics.set("scenario", spec.name.empty() ? scenario_path : spec.name);
  metrics.set("controller", proto->name());
  metrics.set("plant", plant);
  metrics.set("dt", dt);
  metrics.set("model_hash", modelHashHex(model.m));
  metrics.set("plant_model_hash", modelHashHex(plant_model));
  py::dict d = toPython(metrics);
  d["trajectory"] = trajectoryDict(results.front().trajectory);
  return std::move(d);
}

py::object robustness(py::handle model_h, py::handle policy, py::object scenario_h, py::object config_h,
                      int levels, bool quick, const std::string& plant, int threads, py::object name_h,
                      const std::vector<std::string>& set, const std::string& integrator, double accuracy) {
  const Model model = asModel(model_h);
  const std::string base_path = scenario_h.is_none() ? dataFile("models/scenarios/dsp_to_ssp.yaml")
                                                     : py::str(scenario_h).cast<std::string>();
  std::vector<std::string> scen_sets, cfg_sets;
  for (const auto& s : set) {
    if (s.rfind("scenario.", 0) == 0) scen_sets.push_back(s.substr(9));
    else if (s.rfind("config.", 0) == 0) cfg_sets.push_back(s.substr(7));
    else cfg_sets.push_back(s);
  }
  const scenario::ScenarioSpec base = scenario::loadScenario(base_path, scen_sets);
  scenario::RobustnessConfig cfg =
      scenario::loadRobustnessConfig(config_h.is_none() ? std::string() : py::str(config_h).cast<std::string>(), cfg_sets);
  if (quick) cfg.levels = 5;
  if (levels > 0) cfg.levels = levels;
  cfg.validate("robustness config");
  const double dt = base.dt ? *base.dt : model.m.control_dt;
  scenario::RunOptions opt;
  opt.plant_kind = plantKindFrom(plant, "plant");
  opt.plant_options = plantOptions(integrator, accuracy, 0.0);
  opt.on_run = [](long, long) { interruptionPoint(); };
  std::string label;
  bool is_python = false;
  auto proto = controllerFor(policy, model.m, dt, &label, &is_python);
  const std::string name = !name_h.is_none() ? name_h.cast<std::string>()
                           : label == "lqr"   ? "lqr"
                           : is_python        ? label
                                              : "policy";
  scenario::RobustnessResult r;
  {
    SigintGuard guard;
    py::gil_scoped_release nogil;
    r = scenario::runRobustness(base, model.m, *proto, name, cfg, threadsFor(is_python, threads), opt);
  }
  interruptionPoint();
  // robustness.json's entry of this controller, plus the trials (robustness_levels.csv).
  io::Json j = io::Json::object();
  j.set("base_scenario", base_path);
  j.set("levels", cfg.levels);
  j.set("controller", r.controller);
  io::Json s = io::Json::object();
  for (auto& sc : r.scores) s.set(sc.category, sc.score());
  s.set("mean", r.mean());
  j.set("scores", s);
  io::Json trials = io::Json::array();
  for (const auto& t : r.trials) {
    io::Json x = io::Json::object();
    x.set("category", t.category);
    x.set("parameter", t.parameter);
    x.set("level", t.level);
    x.set("value", t.value);
    x.set("unit", t.unit);
    x.set("survived", t.survived);
    x.set("balance_time", t.balance_time);
    trials.push(x);
  }
  j.set("trials", trials);
  j.set("skipped_parameters", io::Json::arrayOf(r.skipped_parameters));
  return toPython(j);
}

TrainedPolicy train(py::handle model_h, py::object config_h, const std::vector<std::string>& set,
                    py::object uncertainty_h, double uncertainty_scale, long seed) {
  const Model model = asModel(model_h);
  learn::TrainConfig config =
      learn::loadTrainConfig(config_h.is_none() ? std::string() : py::str(config_h).cast<std::string>(), set);
  if (seed < 0) throw InputError("seed must be >= 0");
  config.seed = seed;
  std::string uncertainty;
  if (!uncertainty_h.is_none()) {
    uncertainty = py::str(py::module_::import("os").attr("fspath")(uncertainty_h));
    config.randomize.uncertainty = learn::readUncertainty(uncertainty, model.m, uncertainty_scale);
    const auto& u = config.randomize.uncertainty;
    for (size_t i = 0; i < u.parameters.size(); ++i) {
      const double mv = fieldValue(model.m, u.parameters[i]);
      if (std::fabs(mv - u.mean[i]) > 1e-9 * std::max(1.0, std::fabs(u.mean[i])))
        PyErr_WarnEx(PyExc_UserWarning,
                     (uncertainty + ": " + u.parameters[i] + " is " + io::formatDouble(mv) +
                      " in the model but " + io::formatDouble(u.mean[i]) +
                      " in the identification; the training plants are drawn around the identification's value")
                         .c_str(),
                     1);
    }
  }
  config.validate("training config");
  learn::MultiTrainOptions opt;
  opt.threads = 1;
  opt.on_progress = [](size_t, long) { interruptionPoint(); };
  std::vector<std::unique_ptr<learn::Trainer>> trainers;
  {
    SigintGuard guard;
    py::gil_scoped_release nogil;
    trainers = learn::trainSeeds(config, model.m, {seed}, opt);
  }
  interruptionPoint();
  const learn::Trainer& t = *trainers.front();
  auto policy = std::make_shared<learn::Policy>(t.policy());
  const double dt = t.dt();
  TrainedPolicy out;
  static_cast<PolicyObject&>(out) =
      policyObject(learn::makePolicyController(*policy, "trained policy", "q-policy"), "", "", policy, dt);
  out.progress = t.progress();
  out.checks = t.checks();
  return out;
}

PolicyObject loadPolicy(const std::string& path) {
  auto policy = std::make_shared<learn::Policy>(learn::readPolicy(path));
  return policyObject(learn::makePolicyController(*policy, path, "q-policy"), "", path, policy,
                      policy->info.dt);
}

PolicyObject lqr(py::handle model_h, py::object mass_h, py::object dt_h) {
  const Model model = asModel(model_h);
  const double dt = dt_h.is_none() ? model.m.control_dt : dt_h.cast<double>();
  const double mass = mass_h.is_none() ? defaultLqrMass(model.m) : mass_h.cast<double>();
  auto c = std::make_unique<LqrController>(LqrController::design(model.m, mass, dt));
  return policyObject(std::move(c), "lqr", "", nullptr, dt);
}

py::dict simulate(py::handle model_h, py::handle policy, py::handle x0_h, double duration, py::object dt_h,
                  const std::string& plant, py::object out_h, const std::string& integrator, double accuracy,
                  double substep) {
  const Model model = asModel(model_h);
  const double dt = dt_h.is_none() ? model.m.control_dt : dt_h.cast<double>();
  if (!(duration > 0)) throw InputError("duration must be > 0 s");
  const State4 x0 = toState(x0_h, "x0");
  auto p = makePlant(plantKindFrom(plant, "plant"), model.m, plantOptions(integrator, accuracy, substep));
  std::string label;
  bool is_python = false;
  Interruptible ctl(controllerFor(policy, model.m, dt, &label, &is_python));
  Trajectory tr;
  {
    SigintGuard guard;
    py::gil_scoped_release nogil;
    tr = rollout(*p, ctl, x0, duration, dt);
  }
  interruptionPoint();
  if (!out_h.is_none()) tr.writeCsv(py::str(out_h));
  return trajectoryDict(tr);
}

py::dict record(py::handle model_h, double duration, double rate, long seed, double noise, double velocity_noise,
                const std::string& excitation, double amplitude, double f_min, double f_max, py::object lqr_mass_h,
                py::object x0_h, const std::string& plant, py::object out_h) {
  const Model model = asModel(model_h);
  identify::RecordOptions o;
  o.duration_s = duration;
  o.rate_hz = rate;
  o.seed = static_cast<uint64_t>(seed);
  o.noise = noise;
  o.velocity_noise = velocity_noise;
  o.excitation.kind = cli::parseExcitationKind(excitation);
  o.excitation.amplitude = amplitude;
  o.excitation.f_min = f_min;
  o.excitation.f_max = f_max;
  o.lqr_mass = lqr_mass_h.is_none() ? defaultLqrMass(model.m) : lqr_mass_h.cast<double>();
  if (!x0_h.is_none()) o.initial = toState(x0_h, "x0");
  o.plant = plantKindFrom(plant, "plant");
  o.validate();
  identify::RecordResult r;
  {
    py::gil_scoped_release nogil;
    r = identify::record(model.m, o);
  }
  if (!out_h.is_none()) r.measured.writeCsv(py::str(out_h));
  py::dict d;
  d["measured"] = trajectoryDict(r.measured);
  d["truth"] = trajectoryDict(r.truth);
  d["max_theta"] = py::make_tuple(r.max_theta[0], r.max_theta[1]);
  d["max_tau"] = py::make_tuple(r.max_tau[0], r.max_tau[1]);
  d["saturated"] = r.saturated;
  d["velocity_noise"] = r.velocity_noise;
  return d;
}

struct PyIdentifyResult {
  identify::IdentifyResult r;
  std::vector<identify::PreparedLog> logs;
  std::string model_source;
};

// A log given as columns (a dict of arrays such as record()["measured"]) as the CSV text of
// its standard columns, read by the same reader as a file.
std::string columnsCsv(const py::dict& d, const std::string& source) {
  std::vector<std::string> names;
  std::vector<py::array_t<double, py::array::c_style | py::array::forcecast>> cols;
  for (const auto& c : trajectoryColumns())
    if (d.contains(c)) {
      names.push_back(c);
      cols.push_back(py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(d[py::str(c)]));
      if (!cols.back() || cols.back().ndim() != 1)
        throw InputError(source + ": column '" + c + "': expected a 1-d array of numbers");
    }
  if (names.empty()) throw InputError(source + ": no log columns (time, theta1, theta2, ...)");
  const py::ssize_t n = cols[0].shape(0);
  std::string text;
  for (size_t c = 0; c < names.size(); ++c) text += (c ? "," : "") + names[c];
  text += "\n";
  for (size_t c = 0; c < cols.size(); ++c)
    if (cols[c].shape(0) != n) throw InputError(source + ": column '" + names[c] + "' has another length than 'time'");
  for (py::ssize_t i = 0; i < n; ++i) {
    for (size_t c = 0; c < cols.size(); ++c) {
      if (c) text += ',';
      text += io::formatDouble(cols[c].at(i));
    }
    text += '\n';
  }
  return text;
}

PyIdentifyResult identifyLogs(py::sequence logs, py::handle model_h, py::object fit_h,
                              const std::string& method, py::object columns_h, bool validate, double window,
                              double filter, const std::string& prior_sigma, bool delay_grid,
                              const std::string& oe_covariance, bool log_offsets, const std::string& joint_weights,
                              bool log_consistency) {
  const Model model = asModel(model_h);
  identify::IdentifyOptions opt;
  if (!fit_h.is_none()) {
    if (py::isinstance<py::str>(fit_h)) {
      opt.fit = cli::parseFitList(fit_h.cast<std::string>());
    } else {
      std::string f;
      for (auto item : fit_h) f += (f.empty() ? "" : ",") + py::str(item).cast<std::string>();
      opt.fit = cli::parseFitList(f);
    }
  }
  opt.method = cli::parseFitMethod(method);
  opt.validate_model = validate;
  opt.log_consistency = log_consistency;
  opt.prior_sigma = cli::parsePriorSigmas(prior_sigma);
  opt.delay_grid = delay_grid;
  if (oe_covariance != "sandwich" && oe_covariance != "plain")
    throw InputError("oe_covariance '" + oe_covariance + "': expected sandwich or plain");
  opt.output.sandwich = oe_covariance == "sandwich";
  opt.equation.log_offsets = log_offsets;  // --log-offsets per_log; validate() refuses it with output error
  if (joint_weights != "separate" && joint_weights != "pooled")
    throw InputError("joint_weights '" + joint_weights + "': expected separate or pooled");
  opt.equation.pooled_weights = joint_weights == "pooled";  // --joint-weights; equation error only
  if (window > 0) opt.differentiator.half_window_s = window;
  if (filter >= 0) opt.differentiator.filter_s = filter;
  opt.validate();
  identify::ParameterSet::of(opt.fit).setPriors(opt.prior_sigma, model.m);  // fails before any log is read
  if (py::isinstance<py::str>(logs) || py::len(logs) == 0)
    throw InputError("identify: logs must be a list of log files or column dicts, at least one");
  const identify::ColumnMap map =
      columns_h.is_none() ? identify::specColumnMap() : identify::readColumnMap(py::str(columns_h));
  // (path, "") for a file, (source, CSV text) for columns.
  std::vector<std::pair<std::string, std::string>> sources;
  for (size_t i = 0; i < py::len(logs); ++i) {
    py::object item = logs[i];
    if (py::isinstance<py::dict>(item)) {
      const std::string source = "logs[" + std::to_string(i) + "]";
      sources.emplace_back(source, columnsCsv(item.cast<py::dict>(), source));
    } else {
      sources.emplace_back(py::str(py::module_::import("os").attr("fspath")(item)).cast<std::string>(), "");
    }
  }
  PyIdentifyResult out;
  out.model_source = model.source;
  {
    SigintGuard guard;
    py::gil_scoped_release nogil;
    for (const auto& [source, text] : sources)
      out.logs.push_back(identify::prepareLog(text.empty() ? identify::readMotionLog(source, map)
                                                           : identify::parseMotionLog(text, source, map),
                                              model.m, opt.differentiator));
    out.r = identify::identify(model.m, out.logs, opt);
  }
  // The fit itself cannot be cut short; a Ctrl-C during it takes effect here.
  interruptionPoint();
  return out;
}

py::dict progressDict(const std::vector<learn::ProgressRow>& rows) {
  py::dict d;
  std::vector<double> c[7];
  for (const auto& r : rows) {
    c[0].push_back(r.episode); c[1].push_back(r.steps); c[2].push_back(r.ret); c[3].push_back(r.epsilon);
    c[4].push_back(r.alpha); c[5].push_back(r.balance_time); c[6].push_back(static_cast<double>(r.env_steps));
  }
  const auto& names = learn::progressColumns();
  for (size_t i = 0; i < names.size() && i < 7; ++i) d[py::str(names[i])] = array(c[i].data(), c[i].size());
  return d;
}

}  // namespace

void bindJobs(py::module_& m) {
  py::class_<PolicyObject>(m, "Policy", "A controller of the library (a Q-table policy, LQR): act(obs) -> torque")
      .def(
          "act",
          [](PolicyObject& p, py::handle obs, double t) {
            const Torque2 u = p.live->act(toObservation(obs, t));
            return array(u.data(), 2);
          },
          py::arg("obs"), py::arg("t") = 0.0,
          "The commanded torque (ankle, knee) for obs = (θ1, θ2, ω1, ω2, trunk mass)")
      .def("__call__", [](PolicyObject& p, py::handle obs) {
        const Torque2 u = p.live->act(toObservation(obs, 0.0));
        return array(u.data(), 2);
      })
      .def("reset", [](PolicyObject& p) { p.live->reset(); }, "Before each episode (forgets the previous command)")
      .def_property_readonly("name", [](const PolicyObject& p) { return p.name; })
      .def_property_readonly("source", [](const PolicyObject& p) { return p.source; })
      .def_property_readonly("dt", [](const PolicyObject& p) { return p.dt; })
      .def_property_readonly("actions",
                             [](const PolicyObject& p) {
                               py::list l;
                               if (p.policy)
                                 for (const auto& a : p.policy->table.actions()) l.append(py::make_tuple(a[0], a[1]));
                               return l;
                             })
      .def_property_readonly("info",
                             [](const PolicyObject& p) {
                               py::dict d;
                               if (!p.policy) return d;
                               const auto& i = p.policy->info;
                               d["dt"] = i.dt;
                               d["model_hash"] = i.model_hash;
                               d["seed"] = i.seed;
                               d["episodes"] = i.episodes;
                               d["env_steps"] = i.env_steps;
                               d["config_yaml"] = i.config_yaml;
                               return d;
                             })
      .def("save",
           [](const PolicyObject& p, const std::string& path) {
             if (!p.policy) throw InputError(path + ": only a Q-table policy has a file (this is " + p.name + ")");
             learn::writePolicy(path, *p.policy);
           }, py::arg("path"))
      .def("to_bytes", [](const PolicyObject& p) {
        if (!p.policy) throw InputError("only a Q-table policy has a file (this is " + p.name + ")");
        return py::bytes(learn::encodePolicy(*p.policy));
      })
      .def("__repr__", [](const PolicyObject& p) { return "<biped.Policy " + p.name + (p.source.empty() ? "" : " " + p.source) + ">"; });

  py::class_<TrainedPolicy, PolicyObject>(m, "TrainedPolicy", "A policy trained in this process, with its progress")
      .def_property_readonly("progress", [](const TrainedPolicy& p) { return progressDict(p.progress); },
                             "progress.csv's columns as arrays")
      .def_property_readonly("checks", [](const TrainedPolicy& p) {
        py::list l;
        for (const auto& c : p.checks) {
          py::dict d;
          d["episode"] = c.episode;
          d["success"] = c.success;
          d["score"] = c.score;
          d["amplitude"] = c.amplitude;
          l.append(d);
        }
        return l;
      });

  py::class_<PyIdentifyResult>(m, "IdentifyResult", "What biped identify fits: values, errors, intervals, covariance")
      .def_property_readonly("values", [](const PyIdentifyResult& x) {
        py::dict d;
        for (const auto& e : x.r.estimates) d[py::str(e.path)] = e.value;
        return d;
      })
      .def_property_readonly("std_errors", [](const PyIdentifyResult& x) {
        py::dict d;
        for (const auto& e : x.r.estimates) d[py::str(e.path)] = e.identifiable ? py::cast(e.std_error) : py::none();
        return d;
      })
      .def_property_readonly("intervals", [](const PyIdentifyResult& x) {
        py::dict d;
        for (const auto& e : x.r.estimates)
          d[py::str(e.path)] = e.identifiable ? py::object(py::make_tuple(e.lo, e.hi)) : py::object(py::none());
        return d;
      }, "95 % intervals (None where the data determine nothing)")
      .def_property_readonly("covariance", [](const PyIdentifyResult& x) {
        const size_t n = x.r.covariance_paths.size();
        py::array_t<double> a({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(n)});
        auto w = a.mutable_unchecked<2>();
        for (size_t i = 0; i < n; ++i)
          for (size_t j = 0; j < n; ++j) w(i, j) = x.r.covariance[i][j];
        return py::make_tuple(x.r.covariance_paths, a);
      }, "(parameter paths, covariance matrix)")
      .def_property_readonly("validation", [](const PyIdentifyResult& x) { return toPython(identify::validationJson(x.r.validation)); })
      .def_property_readonly("warnings", [](const PyIdentifyResult& x) { return x.r.warnings; })
      .def_property_readonly("calibrated", [](const PyIdentifyResult& x) { return Model{x.r.calibrated, "calibrated"}; })
      .def("json", [](const PyIdentifyResult& x) { return toPython(identify::toJson(identify::resultOf(x.r))); },
           "identify.json as a dict")
      .def("write_report", [](const PyIdentifyResult& x, const std::string& dir) {
        report::writeIdentifyReport(x.r, identify::resultOf(x.r), x.logs, dir);
      }, py::arg("dir"), "DIR/identify.json, the plots and the Ceres summary, as biped identify --report");

  m.def("evaluate", &evaluate, py::arg("model"), py::arg("policy"), py::arg("episodes") = 200, py::arg("seed") = 1000,
        py::arg("duration") = 10.0, py::arg("dt") = py::none(), py::arg("initial") = py::none(),
        py::arg("plant") = "simbody", py::arg("threads") = 1, py::arg("integrator") = "", py::arg("accuracy") = 0.0,
        "biped evaluate: success rate, balance time, limit cycle; the dict of `biped evaluate --json`");
  m.def("scenario", &scenarioRun, py::arg("model"), py::arg("scenario"), py::arg("policy"), py::arg("runs") = 0,
        py::arg("seed") = 1, py::arg("plant") = "simbody", py::arg("plant_model") = py::none(), py::arg("threads") = 2,
        py::arg("set") = std::vector<std::string>{}, py::arg("integrator") = "", py::arg("accuracy") = 0.0,
        "biped scenario: metrics.json's dict, plus run 0's trajectory as arrays");
  m.def("robustness", &robustness, py::arg("model"), py::arg("policy"), py::arg("scenario") = py::none(),
        py::arg("config") = py::none(), py::arg("levels") = 0, py::arg("quick") = false, py::arg("plant") = "simbody",
        py::arg("threads") = 2, py::arg("name") = py::none(), py::arg("set") = std::vector<std::string>{},
        py::arg("integrator") = "", py::arg("accuracy") = 0.0,
        "biped robustness for one controller: scores per category (robustness.json), every trial");
  m.def("train", &train, py::arg("model"), py::arg("config") = py::none(), py::arg("set") = std::vector<std::string>{},
        py::arg("uncertainty") = py::none(), py::arg("uncertainty_scale") = 1.0, py::arg("seed") = 1,
        "biped train (one seed): the policy it writes");
  m.def("load_policy", &loadPolicy, py::arg("path"));
  m.def("lqr", &lqr, py::arg("model"), py::arg("mass") = py::none(), py::arg("dt") = py::none(),
        "The LQR of --controller lqr (designed at the mid phase mass unless `mass`)");
  m.def("simulate", &simulate, py::arg("model"), py::arg("policy") = "none",
        py::arg("x0") = std::vector<double>{0.05, 0, 0, 0}, py::arg("duration") = 10.0, py::arg("dt") = py::none(),
        py::arg("plant") = "simbody", py::arg("out") = py::none(), py::arg("integrator") = "",
        py::arg("accuracy") = 0.0, py::arg("substep") = 0.0,
        "biped simulate: the trajectory as arrays (and its CSV with out=)");
  m.def("record", &record, py::arg("model"), py::arg("duration") = 30.0, py::arg("rate") = 200.0, py::arg("seed") = 1,
        py::arg("noise") = 0.002, py::arg("velocity_noise") = -1.0, py::arg("excitation") = "chirp",
        py::arg("amplitude") = 2.0, py::arg("f_min") = 0.2, py::arg("f_max") = 2.0, py::arg("lqr_mass") = py::none(),
        py::arg("x0") = py::none(), py::arg("plant") = "simbody", py::arg("out") = py::none(),
        "biped record: a synthetic closed-loop log (and its CSV with out=)");
  m.def("identify", &identifyLogs, py::arg("logs"), py::arg("model"), py::arg("fit") = py::none(),
        py::arg("method") = "both", py::arg("columns") = py::none(), py::arg("validate") = true,
        py::arg("window") = 0.0, py::arg("filter") = -1.0, py::arg("prior_sigma") = "", py::arg("delay_grid") = true,
        py::arg("oe_covariance") = "sandwich", py::arg("log_offsets") = false, py::arg("joint_weights") = "separate",
        py::arg("log_consistency") = true,
        "biped identify: fit parameters to logs (files, or dicts of columns as record() returns)");
  m.def("data_file", &dataFile, py::arg("rel"), "A file the package ships (models/...), found from any directory");
  m.def("robustness_categories", [] { return scenario::robustnessCategories(); });
}

}  // namespace biped::python
