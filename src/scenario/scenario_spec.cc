#include "biped/scenario/scenario_spec.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"
#include "biped/model/model_yaml.h"
#include "model/phase_yaml.h"

namespace biped::scenario {

namespace {

std::array<double, 4> four(io::FieldReader& r, const std::string& key, std::array<double, 4> fallback) {
  const std::vector<double> v = r.numbers(key, std::vector<double>(fallback.begin(), fallback.end()));
  if (v.size() != 4) r.fail(key, "expected 4 numbers [theta1, theta2, omega1, omega2]");
  return {v[0], v[1], v[2], v[3]};
}

// "file:line" of a list element, for messages raised after parsing.
std::string elementWhere(const io::FieldReader& r, const std::string& key) {
  std::string w = r.where(key);
  const size_t k = w.find(": key '");
  return k == std::string::npos ? w : w.substr(0, k);
}

PhaseSpec readPhase(io::FieldReader p) {
  PhaseSpec s;
  const std::string kind = p.choice("schedule", {"model", "constant", "time", "state"}, "model");
  s.kind = kind == "constant" ? PhaseSpec::Kind::kConstant
           : kind == "time"   ? PhaseSpec::Kind::kTime
           : kind == "state"  ? PhaseSpec::Kind::kState
                              : PhaseSpec::Kind::kModel;
  s.profile = parseProfile(p.choice("profile", {"linear", "smoothstep", "minimum_jerk"}, "smoothstep"));
  s.start_in_single = p.choice("start", {"double", "single"}, "double") == "single";
  s.step_length = p.positive("step_length", 0.3);
  if (p.has("mass")) s.constant_mass = p.positive("mass", 1.0);
  else p.number("mass", 0.0);  // registers the key for suggestions
  std::vector<io::FieldReader> list = p.children("transitions", true);
  p.finish();
  if (s.kind != PhaseSpec::Kind::kConstant && s.constant_mass)
    p.fail("mass", "only a constant schedule takes a mass");
  s.transitions = readTransitions(list, s.start_in_single);
  if (s.kind == PhaseSpec::Kind::kTime && s.transitions.empty())
    p.fail("transitions", "a time schedule needs at least one transition");
  if (s.kind != PhaseSpec::Kind::kTime && !s.transitions.empty())
    p.fail("transitions", "only a time schedule takes transitions");
  return s;
}

Push readPush(io::FieldReader& r) {
  Push p;
  p.where = elementWhere(r, "time");
  p.time = r.number("time", std::nullopt, 0.0);
  p.duration = r.positive("duration", 0.1);
  const bool f = r.has("force"), j = r.has("impulse"), t = r.has("torque");
  const double force = r.number("force", 0.0);
  const double impulse = r.number("impulse", 0.0);
  const std::vector<double> torque = r.numbers("torque", std::vector<double>{0.0, 0.0});
  r.finish();  // unknown (e.g. misspelt) keys first: they explain a missing one
  if (int(f) + int(j) + int(t) != 1)
    r.fail(f ? "force" : j ? "impulse" : "time",
           "a push needs exactly one of force (N), impulse (N s) or torque ([tau1, tau2] N m)");
  if (t) {
    if (torque.size() != 2) r.fail("torque", "expected 2 numbers [tau1, tau2] (N m)");
    p.is_torque = true;
    p.torque = {torque[0], torque[1]};
  } else {
    p.force = f ? force : impulse / p.duration;
  }
  return p;
}

Mismatch readMismatch(io::FieldReader& r) {
  Mismatch m;
  m.where = elementWhere(r, "field");
  m.field = r.string("field", "");
  const bool v = r.has("value"), s = r.has("scale");
  const double value = r.number("value", 0.0);
  const double scale = r.number("scale", 1.0);
  r.finish();
  if (m.field.empty()) r.fail("field", "missing (a model field path such as ankle.damping)");
  BipedModel probe;
  if (!findField(probe, m.field)) {
    std::string best;
    size_t bestd = 1000;
    forEachField(probe, [&](const std::string& p, double) {
      const size_t d = io::editDistance(m.field, p);
      if (d < bestd) { bestd = d; best = p; }
    });
    r.fail("field", "no model field '" + m.field + "'" +
                        (bestd <= 4 ? " (did you mean '" + best + "'?)" : ""));
  }
  if (v == s) r.fail("field", "a mismatch needs exactly one of value or scale");
  m.is_scale = s;
  m.amount = s ? scale : value;
  return m;
}

}  // namespace

MassSchedule PhaseSpec::schedule(const BipedModel& m) const {
  switch (kind) {
    case Kind::kModel: return MassSchedule::fromModel(m);
    case Kind::kConstant:
      return MassSchedule::constant(constant_mass ? *constant_mass
                                                  : m.phase.trunk_mass_single_support);
    case Kind::kState:
      return MassSchedule::stateShare(m.phase.trunk_mass_double_support,
                                      m.phase.trunk_mass_single_support, step_length,
                                      m.shank.length, m.trunk.com, profile);
    case Kind::kTime: {
      BipedModel copy = m;
      copy.phase.schedule = ScheduleKind::kTime;
      copy.phase.profile = profile;
      copy.phase.start_in_single = start_in_single;
      copy.phase.transitions = transitions;
      return MassSchedule::fromModel(copy);
    }
  }
  return MassSchedule::fromModel(m);
}

BipedModel ScenarioSpec::plantModel(const BipedModel& nominal) const {
  if (mismatch.empty()) return nominal;
  BipedModel m = nominal;
  for (const auto& mm : mismatch) {
    double* v = findField(m, mm.field);
    if (!v) throw InputError(mm.where + ": no model field '" + mm.field + "'");
    *v = mm.is_scale ? *v * mm.amount : mm.amount;
  }
  // Validate, so a mismatch cannot build a plant the model file would have refused.
  try {
    m.validate("plant model");
    return m;
  } catch (const InputError& e) {
    std::string list;
    for (const auto& mm : mismatch) list += (list.empty() ? "" : ", ") + mm.field;
    throw InputError(mismatch.front().where + ": mismatch (" + list +
                     ") makes the plant model invalid: " + e.what());
  }
}

static ScenarioSpec scenarioFromYaml(const YAML::Node& root, const std::string& source) {
  io::FieldReader r(root, source);
  ScenarioSpec s;
  s.source = source;
  s.name = r.string("name", "");
  s.description = r.string("description", "");
  s.duration = r.positive("duration", 5.0);
  if (r.has("dt")) s.dt = r.positive("dt", 0.02);
  else r.number("dt", 0.0);
  s.initial = four(r, "initial", {0.0, 0.0, 0.0, 0.0});
  s.phase = readPhase(r.child("phase", true));
  for (auto& p : r.children("pushes", true)) s.pushes.push_back(readPush(p));

  io::FieldReader n = r.child("sensor_noise", true);
  const char* channels[4] = {"theta1", "theta2", "omega1", "omega2"};
  for (int i = 0; i < 4; ++i) s.sensor_noise.sigma[i] = n.number(channels[i], 0.0, 0.0);
  n.finish();

  io::FieldReader a = r.child("actuation", true);
  const bool has_delay = a.has("delay"), has_steps = a.has("delay_steps");
  s.actuation.delay = a.number("delay", 0.0, 0.0);
  s.actuation.delay_steps = a.integer("delay_steps", 0, 0, 1000);
  s.actuation.lag = a.number("lag", 0.0, 0.0);
  s.actuation.torque_noise = a.number("torque_noise", 0.0, 0.0);
  a.finish();
  if (has_delay && has_steps) a.fail("delay_steps", "give the delay in seconds or in steps, not both");

  for (auto& m : r.children("mismatch", true)) s.mismatch.push_back(readMismatch(m));

  io::FieldReader z = r.child("randomize", true);
  s.randomize.initial = four(z, "initial", s.randomize.initial);
  for (double w : s.randomize.initial)
    if (w < 0) z.fail("initial", "half-widths must be >= 0");
  s.randomize.push_time = z.number("push_time", s.randomize.push_time, 0.0);
  z.finish();

  io::FieldReader f = r.child("failure", true);
  s.bounds.theta1 = f.positive("theta1", FailureBounds{}.theta1);
  s.bounds.theta2 = f.positive("theta2", FailureBounds{}.theta2);
  f.finish();
  r.finish();

  s.validate();
  return s;
}

void ScenarioSpec::validate() const {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(source + ": key '" + key + "': " + what);
  };
  if (!(duration > 0) || !std::isfinite(duration)) fail("duration", "must be > 0 s");
  if (dt && !(*dt > 0)) fail("dt", "must be > 0 s");
  for (double v : initial)
    if (!std::isfinite(v)) fail("initial", "must be finite");
  for (const auto& p : pushes) {
    if (!(p.duration > 0)) throw InputError(p.where + ": push duration must be > 0 s");
    if (!(p.time >= 0)) throw InputError(p.where + ": push time must be >= 0 s");
    if (p.time >= duration)
      throw InputError(p.where + ": push at " + io::formatDouble(p.time) +
                       " s starts after the scenario ends (duration " + io::formatDouble(duration) + " s)");
  }
  for (double sg : sensor_noise.sigma)
    if (!(sg >= 0)) fail("sensor_noise", "sigma must be >= 0");
  if (!(actuation.delay >= 0)) fail("actuation.delay", "must be >= 0 s");
  if (actuation.delay_steps < 0) fail("actuation.delay_steps", "must be >= 0");
  if (!(actuation.lag >= 0)) fail("actuation.lag", "must be >= 0 s");
  if (!(actuation.torque_noise >= 0)) fail("actuation.torque_noise", "must be >= 0 N m");
  for (double w : randomize.initial)
    if (!(w >= 0)) fail("randomize.initial", "half-widths must be >= 0");
  if (!(randomize.push_time >= 0)) fail("randomize.push_time", "must be >= 0 s");
  if (!(bounds.theta1 > 0 && bounds.theta2 > 0)) fail("failure", "bounds must be > 0 rad");
  BipedModel probe;
  for (const auto& m : mismatch)
    if (!findField(probe, m.field)) throw InputError(m.where + ": no model field '" + m.field + "'");
}

ScenarioSpec parseScenario(const std::string& text, const std::string& source,
                           const std::vector<std::string>& overrides) {
  return scenarioFromYaml(io::parseYaml(text, source, overrides), source);
}

ScenarioSpec loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return scenarioFromYaml(io::loadYaml(path, overrides), path);
}

std::string resolvedScenarioYaml(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Emitter e;
  e << io::loadYaml(path, overrides);
  return std::string("# resolved from ") + path + "\n" + e.c_str() + "\n";
}

}  // namespace biped::scenario
