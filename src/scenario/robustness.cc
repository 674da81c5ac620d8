#include "biped/scenario/robustness.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "biped/core/random.h"
#include "io/yaml_fields.h"

namespace biped::scenario {

namespace {

const RobustnessCategory kCategories[] = {
    {"model", "model inaccuracy (parameter scale)", "x nominal"},
    {"velocity_noise", "velocity noise (sigma on omega1, omega2)", "rad/s"},
    {"torque_noise", "torque noise (sigma on the applied torque)", "N m"},
    {"torque_response", "torque response (first-order lag time constant)", "s"},
    {"time_delay", "time delay (command to torque)", "s"},
    {"perturbation", "perturbations (one body push, impulse)", "N s"},
};

double level(double max, int i, int levels) { return levels > 1 ? max * i / (levels - 1) : max; }

// The nominal model with one parameter scaled; false if the parameter is 0 (nothing
// to scale).
bool scaledModel(const BipedModel& nominal, const std::string& p, double s, BipedModel& out) {
  out = nominal;
  if (p == "shank.length") {
    if (nominal.shank.length == 0) return false;
    out.shank.length *= s;
    out.shank.com *= s;
    return true;
  }
  if (p == "trunk.com") {
    if (nominal.trunk.com == 0) return false;
    out.trunk.com *= s;
    out.trunk.length *= s;
    return true;
  }
  if (p == "trunk.mass") {
    out.trunk.mass *= s;
    out.phase.trunk_mass_double_support *= s;
    out.phase.trunk_mass_single_support *= s;
    return true;
  }
  double* v = findField(out, p);
  if (!v) throw InputError("robustness: no model parameter '" + p + "'");
  if (*v == 0) return false;
  *v *= s;
  return true;
}

struct Job {
  Trial trial;
  ScenarioSpec spec;
  BipedModel plant;
  uint64_t seed;
};

}  // namespace

const std::vector<RobustnessCategory>& robustnessCategoryInfo() {
  static const std::vector<RobustnessCategory> v(std::begin(kCategories), std::end(kCategories));
  return v;
}

void RobustnessConfig::validate(const std::string& source) const {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(source + ": key '" + key + "': " + what);
  };
  if (levels < 2) fail("levels", "must be >= 2");
  if (!(model_range >= 0 && model_range <= 0.95)) fail("model.range", "must be in [0, 0.95]");
  BipedModel probe;
  for (const auto& p : model_parameters)
    if (p != "trunk.mass" && !findField(probe, p)) fail("model.parameters", "no model field '" + p + "'");
  if (!(velocity_noise_max >= 0)) fail("velocity_noise.max", "must be >= 0 rad/s");
  if (!(torque_noise_max >= 0)) fail("torque_noise.max", "must be >= 0 N m");
  if (!(lag_max >= 0)) fail("torque_response.max_lag", "must be >= 0 s");
  if (!(delay_max >= 0)) fail("time_delay.max", "must be >= 0 s");
  if (!(push_impulse_max >= 0)) fail("perturbation.max_impulse", "must be >= 0 N s");
  if (!(push_duration > 0)) fail("perturbation.duration", "must be > 0 s");
  if (!(push_window_start >= 0 && push_window_end >= push_window_start))
    fail("perturbation.window_end", "window must satisfy 0 <= start <= end");
}

double RobustnessConfig::maxLevel(size_t category) const {
  switch (category) {
    case 1: return velocity_noise_max;
    case 2: return torque_noise_max;
    case 3: return lag_max;
    case 4: return delay_max;
    case 5: return push_impulse_max;
  }
  return model_range;
}

double RobustnessResult::mean() const {
  double m = 0;
  for (const auto& s : scores) m += s.score();
  return scores.empty() ? 0.0 : m / static_cast<double>(scores.size());
}

const std::vector<std::string>& robustnessCategories() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> v;
    for (auto& c : kCategories) v.push_back(c.name);
    return v;
  }();
  return names;
}

RobustnessConfig robustnessConfigFromYaml(const std::string& text, const std::string& source,
                                          const std::vector<std::string>& sets) {
  io::FieldReader r(io::parseYaml(text, source, sets), source);
  RobustnessConfig c;
  c.levels = static_cast<int>(r.integer("levels", c.levels, 2, 1000));
  c.seed = static_cast<uint64_t>(r.integer("seed", 1, 0));
  io::FieldReader m = r.child("model", true);
  c.model_range = m.number("range", c.model_range, 0.0, 0.95);
  if (m.has("parameters")) {
    c.model_parameters.clear();
    YAML::Node list = m.raw("parameters");
    if (!list.IsSequence()) m.fail("parameters", "expected a list of model field paths");
    BipedModel probe;
    for (size_t i = 0; i < list.size(); ++i) {
      const std::string p = list[i].IsScalar() ? list[i].Scalar() : "";
      if (p != "trunk.mass" && !findField(probe, p))
        m.fail("parameters", "element " + std::to_string(i) + ": no model field '" + p + "'");
      c.model_parameters.push_back(p);
    }
  } else {
    m.raw("parameters");
  }
  m.finish();
  c.velocity_noise_max = r.child("velocity_noise", true).number("max", c.velocity_noise_max, 0.0);
  c.torque_noise_max = r.child("torque_noise", true).number("max", c.torque_noise_max, 0.0);
  c.lag_max = r.child("torque_response", true).number("max_lag", c.lag_max, 0.0);
  c.delay_max = r.child("time_delay", true).number("max", c.delay_max, 0.0);
  io::FieldReader p = r.child("perturbation", true);
  c.push_impulse_max = p.number("max_impulse", c.push_impulse_max, 0.0);
  c.push_duration = p.positive("duration", c.push_duration);
  c.push_window_start = p.number("window_start", c.push_window_start, 0.0);
  c.push_window_end = p.number("window_end", c.push_window_end, c.push_window_start);
  p.finish();
  r.finish();
  c.validate(source);
  return c;
}

RobustnessConfig loadRobustnessConfig(const std::string& path, const std::vector<std::string>& sets) {
  if (path.empty()) return robustnessConfigFromYaml("{}", "(built-in defaults)", sets);
  return robustnessConfigFromYaml(io::readFile(path), path, sets);
}

std::string robustnessConfigYaml(const RobustnessConfig& c) {
  using io::formatDouble;
  std::ostringstream o;
  o << "levels: " << c.levels << "\nseed: " << c.seed << "\nmodel:\n  range: " << formatDouble(c.model_range)
    << "   # +- share\n  parameters: [";
  for (size_t i = 0; i < c.model_parameters.size(); ++i) o << (i ? ", " : "") << c.model_parameters[i];
  o << "]\nvelocity_noise: {max: " << formatDouble(c.velocity_noise_max) << "}   # rad/s\n"
    << "torque_noise: {max: " << formatDouble(c.torque_noise_max) << "}   # N m\n"
    << "torque_response: {max_lag: " << formatDouble(c.lag_max) << "}   # s\n"
    << "time_delay: {max: " << formatDouble(c.delay_max) << "}   # s\n"
    << "perturbation: {max_impulse: " << formatDouble(c.push_impulse_max)
    << ", duration: " << formatDouble(c.push_duration) << ", window_start: " << formatDouble(c.push_window_start)
    << ", window_end: " << formatDouble(c.push_window_end) << "}   # N s, s\n";
  return o.str();
}

namespace {

// Every trial of the benchmark, in a fixed order: each model parameter's levels, then
// velocity noise, torque noise, torque response, time delay and perturbations. The
// parameters that are 0 in the model (nothing to scale) go to `skipped`.
std::vector<Job> robustnessJobs(const ScenarioSpec& base, const BipedModel& model, const RobustnessConfig& c,
                                std::vector<std::string>& skipped) {
  std::vector<Job> jobs;
  const int L = c.levels;
  auto add = [&](const std::string& cat, const std::string& param, int i, double value,
                 const std::string& unit, ScenarioSpec spec, const BipedModel& plant) {
    Job j{Trial{cat, param, i, value, unit, false, 0.0}, std::move(spec), plant,
          runSeed(c.seed, jobs.size())};
    jobs.push_back(std::move(j));
  };
  for (const auto& p : c.model_parameters) {
    BipedModel probe;
    if (!scaledModel(model, p, 1.0, probe)) {
      skipped.push_back(p);
      continue;
    }
    for (int i = 0; i < L; ++i) {
      const double s = 1.0 - c.model_range + (L > 1 ? 2.0 * c.model_range * i / (L - 1) : 0.0);
      BipedModel m;
      scaledModel(model, p, s, m);
      add("model", p, i, s, "x nominal", base, m);
    }
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    const double v = level(c.velocity_noise_max, i, L);
    s.sensor_noise.sigma[2] = s.sensor_noise.sigma[3] = v;
    add("velocity_noise", "omega1, omega2", i, v, "rad/s", s, model);
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    s.actuation.torque_noise = level(c.torque_noise_max, i, L);
    add("torque_noise", "tau", i, s.actuation.torque_noise, "N m", s, model);
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    s.actuation.lag = level(c.lag_max, i, L);
    add("torque_response", "lag", i, s.actuation.lag, "s", s, model);
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    s.actuation.delay = base.actuation.delay + level(c.delay_max, i, L);
    add("time_delay", "delay", i, level(c.delay_max, i, L), "s", s, model);
  }
  for (int i = 0; i < L; ++i) {
    ScenarioSpec s = base;
    const double J = level(c.push_impulse_max, i, L);
    // Time and direction of the push from the trial's own seed.
    Rng rng(runSeed(c.seed ^ 0x5055534855ull, static_cast<uint64_t>(i)));
    Push p;
    p.time = c.push_window_start + rng.uniform() * (c.push_window_end - c.push_window_start);
    p.duration = c.push_duration;
    p.force = (rng.uniform() < 0.5 ? -1.0 : 1.0) * J / c.push_duration;
    p.where = "robustness perturbation";
    if (p.time < s.duration) s.pushes.push_back(p);
    add("perturbation", "body push", i, J, "N s", s, model);
  }

  return jobs;
}

}  // namespace

RobustnessResult runRobustness(const ScenarioSpec& base, const BipedModel& model,
                               const Controller& prototype, const std::string& controller_name,
                               const RobustnessConfig& c, int threads, const RunOptions& options) {
  c.validate();
  RobustnessResult res;
  res.controller = controller_name;
  std::vector<Job> jobs = robustnessJobs(base, model, c, res.skipped_parameters);
  std::atomic<long> finished{0};
  parallelRuns(static_cast<int>(jobs.size()), threads, prototype, [&](int k, Controller& ctl) {
    Job& j = jobs[k];
    RunResult r = runScenario(j.spec, model, j.plant, ctl, j.seed, false, options);
    j.trial.survived = r.metrics.survived;
    j.trial.balance_time = r.metrics.balance_time;
    if (options.on_run) options.on_run(++finished, static_cast<long>(jobs.size()));
  });
  for (auto& cat : robustnessCategories()) {
    CategoryScore s{cat, 0, 0};
    for (auto& j : jobs)
      if (j.trial.category == cat) {
        ++s.trials;
        s.successes += j.trial.survived;
      }
    res.scores.push_back(s);
  }
  for (auto& j : jobs) res.trials.push_back(j.trial);
  return res;
}

}  // namespace biped::scenario
