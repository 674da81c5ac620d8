#include "biped/learn/train_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "biped/control/actuation_margin.h"
#include "biped/control/lqr.h"
#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"
#include "learn/randomize_yaml.h"

namespace biped::learn {

using io::FieldReader;
using io::formatDouble;

namespace {
// The config file's words, indexed by the enums' values.
const std::vector<std::string> kShapeNames = {"linear", "exponential", "constant"};
const std::vector<std::string> kPlantNames = {"analytic", "simbody"};
const std::vector<std::string> kPriorNames = {"none", "lqr"};
const std::vector<std::string> kPriorGainNames = {"per_bin", "lag_margin", "mid_mass"};
const std::vector<std::string> kEstimatorNames = {"none", "kalman"};
const std::vector<std::string> kPlanningStatesNames = {"nodes", "sampled", "averaged"};

// The enum of `key`'s word among `names` (absent: `base`).
template <class E>
E readEnum(FieldReader& r, const std::string& key, const std::vector<std::string>& names, E base) {
  const std::string word = r.choice(key, names, names[static_cast<size_t>(base)]);
  return static_cast<E>(std::find(names.begin(), names.end(), word) - names.begin());
}
}  // namespace

const char* shapeName(ScheduleShape s) { return kShapeNames[static_cast<size_t>(s)].c_str(); }
const char* priorName(Prior p) { return kPriorNames[static_cast<size_t>(p)].c_str(); }
const char* priorGainName(PriorGain g) { return kPriorGainNames[static_cast<size_t>(g)].c_str(); }
const char* planningStatesName(PlanningStates s) { return kPlanningStatesNames[static_cast<size_t>(s)].c_str(); }

double Schedule::at(double progress) const {
  if (shape == ScheduleShape::kConstant) return start;
  const double p = std::clamp(progress / over, 0.0, 1.0);
  if (shape == ScheduleShape::kLinear) return start + (end - start) * p;
  // exponential: geometric interpolation (both ends > 0), else linear
  if (start > 0 && end > 0) return start * std::pow(end / start, p);
  return start + (end - start) * p;
}

void TrainConfig::validate(const std::string& source) const {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(source + ": " + key + ": " + what);
  };
  auto finite = [](double v) { return std::isfinite(v); };
  plant_options.validate(source + ": plant_options");
  if (!(dt >= 0) || !finite(dt)) fail("dt", "must be >= 0 s");
  if (episodes < 1) fail("episodes", "must be >= 1");
  if (max_steps < 1) fail("max_steps", "must be >= 1");
  static const char* const kModes[] = {"mode1", "mode2", "mode3", "mode4"};
  for (size_t i = 0; i < axes.size(); ++i) {
    const GridAxisSpec& a = axes[i];
    if (a.edges.empty() && (a.bins < 1 || !(a.range > 0) || !(a.ratio > 0) || !finite(a.range) || !finite(a.ratio)))
      fail(std::string("state.") + kModes[i], "needs bins >= 1, range > 0 and ratio > 0 (or edges)");
  }
  if (ankle_levels.empty()) fail("actions.ankle", "needs at least one torque level");
  if (knee_levels.empty()) fail("actions.knee", "needs at least one torque level");
  for (double v : ankle_levels) if (!finite(v)) fail("actions.ankle", "levels must be finite");
  for (double v : knee_levels) if (!finite(v)) fail("actions.knee", "levels must be finite");
  if (!(alpha.start >= 0 && alpha.start <= 1))
    fail("learning.alpha.start", "must be in [0, 1] (0: the episodes do not update the table)");
  if (!(alpha.end >= 0 && alpha.end <= 1)) fail("learning.alpha.end", "must be in [0, 1]");
  if (!(epsilon.start >= 0 && epsilon.start <= 1)) fail("learning.epsilon.start", "must be in [0, 1]");
  if (!(epsilon.end >= 0 && epsilon.end <= 1)) fail("learning.epsilon.end", "must be in [0, 1]");
  for (const Schedule* sc : {&alpha, &epsilon})
    if (!(sc->over > 0 && sc->over <= 1)) fail("learning.schedule.over", "must be in (0, 1]");
  if (!(gamma >= 0 && gamma <= 1)) fail("learning.gamma", "must be in [0, 1]");
  if (!(lambda >= 0 && lambda <= 1)) fail("learning.lambda", "must be in [0, 1]");
  if (!finite(q_init)) fail("learning.q_init", "must be finite");
  if (planning.every < 0) fail("learning.planning.every", "must be >= 0");
  if (planning.sweeps < 1) fail("learning.planning.sweeps", "must be >= 1");
  if (!(planning.push >= 0 && planning.push <= 1)) fail("learning.planning.push", "must be in [0, 1]");
  if (planning.horizon > 1 && planning.states != PlanningStates::kAveraged)
    fail("learning.planning.horizon", "more than 1 step needs states: averaged (the other updates write the table during the sweep)");
  if (!(planning.alpha.start > 0 && planning.alpha.start <= 1)) fail("learning.planning.alpha.start", "must be in (0, 1]");
  if (!(planning.alpha.end >= 0 && planning.alpha.end <= 1)) fail("learning.planning.alpha.end", "must be in [0, 1]");
  if (!(planning.alpha.over > 0 && planning.alpha.over <= 1)) fail("learning.planning.alpha.over", "must be in (0, 1]");
  for (double v : {reward.failure, reward.step, reward.angle_cost, reward.rate_cost, reward.torque_cost,
                   reward.torque_rate_cost})
    if (!finite(v)) fail("reward", "every term must be finite");
  if (!(failure.theta1 > 0) || !(failure.theta2 > 0)) fail("failure", "bounds must be > 0 rad");
  for (int k = 0; k < 4; ++k)
    if (!(initial[k] >= 0) || !finite(initial[k])) fail("initial", "half-widths must be >= 0");
  if (random_mass && !(mass_min > 0 && mass_min <= mass_max && finite(mass_max)))
    fail("trunk_mass", "needs 0 < min <= max kg");
  auto interval = [&](const Interval& v, const std::string& key) {
    if (!(v.lo >= 0 && v.lo <= v.hi) || !finite(v.hi)) fail("randomize." + key, "needs 0 <= lo <= hi");
  };
  interval(randomize.sensor_theta, "sensor_noise.theta");
  interval(randomize.sensor_omega, "sensor_noise.omega");
  interval(randomize.torque_noise, "torque_noise");
  interval(randomize.delay, "delay");
  interval(randomize.lag, "lag");
  interval(randomize.push.impulse, "push.impulse");
  if (!(randomize.push.probability >= 0 && randomize.push.probability <= 1))
    fail("randomize.push.probability", "must be in [0, 1]");
  if (estimator.active() && !(estimator.sigma_theta > 0 && estimator.sigma_omega > 0 && estimator.sigma_torque > 0))
    fail("estimator", "sigmas must be > 0");
  if (!(estimator.sigma_push >= 0) || !finite(estimator.sigma_push)) fail("estimator.sigma_push", "must be >= 0 N");
  if (!(estimator.gate >= 0) || !finite(estimator.gate)) fail("estimator.gate", "must be >= 0");
  if (check.every < 0) fail("check.every", "must be >= 0");
  if (check.every > 0 && check.episodes < 1) fail("check.episodes", "must be >= 1");
  if (!(check.amplitude_weight >= 0) || !finite(check.amplitude_weight))
    fail("check.amplitude_weight", "must be >= 0");
  if (progress_every < 1) fail("progress_every", "must be >= 1");
  if (checkpoint_every < 0) fail("checkpoint_every", "must be >= 0");
  if (seed < 0) fail("seed", "must be >= 0");
}

TrainConfig TrainConfig::defaults() {
  TrainConfig c;
  c.plant = PlantKind::kAnalytic;
  c.plant_options.substep = 0.02;  // vern7: one substep per 20 ms step where that meets its tolerance
  c.episodes = 50;  // each after one planning sweep
  c.max_steps = 500;
  c.coordinates = Coordinates::kEigen;
  // The ingredients (docs/learn.md, the ablation): multilinear Q between the nodes of an
  // eigen grid, fine near 0 on every mode, a trunk-mass axis, 27 torque levels (fine
  // near 0), planning sweeps on the twin that learn the values from nothing (bounded,
  // averaged updates over 10-step backups), a Kalman filter in front of the table, and
  // greedy checks on nominal and randomized plants that prefer the smaller residual
  // limit cycle. The recipe follows the model.
  c.axes[0] = {24, 0.1, 1.25, {}};   // fast unstable mode (knee folding), rad
  c.axes[1] = {24, 0.05, 1.25, {}};  // slow unstable mode (leaning), rad
  // Stable modes fine near 0 too: coarse cells there carry the failure value of the
  // outer nodes into upright's (docs/learn.md, what the sweeps' values are).
  c.axes[2] = {8, 0.06, 1.5, {}};    // slow stable mode
  c.axes[3] = {8, 0.1, 1.5, {}};     // fast stable mode
  c.interpolate = true;
  c.mass_axis.bins = 3;
  c.mass_axis.min = 3.25;
  c.mass_axis.max = 9.25;
  c.ankle_levels = {-10, -6, -4, -2.5, -1.5, -1, -0.75, -0.5, -0.35, -0.2, -0.1, -0.05, -0.025, 0,
                    0.025, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1, 1.5, 2.5, 4, 6, 10};
  // Torques between the levels: the residual cycle of the level spacing goes (docs/learn.md).
  c.parabolic_readout = true;
  // The episodes' own updates are off: on top of the sweeps they enlarge the residual
  // cycle (docs/learn.md, the ablation); the sweeps learn the values.
  c.alpha = {0.0, 0.0, ScheduleShape::kConstant, 1.0};
  c.epsilon = {0.01, 0.0, ScheduleShape::kLinear, 0.8};
  c.gamma = 0.99;
  c.planning.every = 1;
  c.planning.sweeps = 1;
  c.planning.alpha = {0.5, 0.1, ScheduleShape::kLinear, 1.0};
  c.planning.states = PlanningStates::kAveraged;  // each value a mean of targets: bounded
  c.planning.horizon = 10;  // 10 control steps of motion per read of the grid
  // Each row's transitions under a delay and a lag drawn from randomize (below): a
  // plant without them rewards a stiffer feedback than the real loop tolerates.
  c.planning.actuation = true;
  c.adapt_to_model = true;
  c.prior = Prior::kNone;  // the table is learned from nothing (learning.prior=lqr: a start table)
  // With learning.prior=lqr: each mass bin's prior with at least the mid-mass design's
  // linear lag margin at the bin's mass (docs/learn.md, the linear margins).
  c.prior_gain = PriorGain::kLagMargin;
  c.reward = {-1.0, 0.0, 0.01, 1e-4, 1e-3};
  c.initial = State4(0.05, 0.05, 0.05, 0.05);
  c.random_mass = true;
  c.mass_min = 4.0;
  c.mass_max = 8.5;
  c.check = {20, 100, {4.0, 8.5}, true};
  c.check.randomized = 100;  // plants drawn like training's, from validation streams
  c.check.amplitude_weight = 1.0;
  c.check.initial = true;  // the start table itself competes in keep-best
  c.randomize.push.probability = 0.3;
  c.randomize.push.impulse = {0.0, 0.8};
  c.randomize.push.duration = 0.1;
  c.randomize.push.window = {0.5, 8.0};
  // Up to about half the lag margin and a third of the delay margin of the model's LQR
  // (written for the paper's 10.6 and 8.7 ms; adapt_to_model scales them).
  c.randomize.lag = {0.0, 0.005};
  c.randomize.delay = {0.0, 0.003};
  c.estimator.kind = EstimatorKind::kKalman;
  c.estimator.sigma_theta = 0.002;
  c.estimator.sigma_omega = 0.05;
  c.estimator.sigma_torque = 2.0;
  // Gated push-aware filter: σ_push = the training pushes' largest force (0.8 N s over
  // 0.1 s), gate = the χ²(2) 99.9 % quantile of the angle innovation.
  c.estimator.sigma_push = 8.0;
  c.estimator.gate = 13.8;
  c.progress_every = 20;
  c.checkpoint_every = 100;
  return c;
}

TrainConfig TrainConfig::paper() {
  TrainConfig c = defaults();  // what the paper leaves open stays as in the default
  c.episodes = 14000;
  c.max_steps = 500;
  c.coordinates = Coordinates::kAngles;
  // Table 1: θ1 6 boxes, θ2 3, θ̇1 3, θ̇2 3 (= 162).
  for (auto& a : c.axes) a = GridAxisSpec{};
  c.axes[0].edges = {-0.21, -0.11, 0.0, 0.11, 0.21};
  c.axes[1].edges = {-0.104, 0.104};
  c.axes[2].edges = {-2.09, 2.09};
  c.axes[3].edges = {-1.05, 1.05};
  c.mass_axis = MassAxisSpec{};
  c.eigen_masses.clear();
  c.interpolate = false;
  c.previous_command_edges.clear();
  c.prior = Prior::kNone;
  c.prior_gain = PriorGain::kPerBin;
  c.randomize = RandomizeSpec{};
  c.estimator = EstimatorSpec{};
  c.check.initial = false;
  c.check.amplitude_weight = 0.0;
  c.ankle_levels = {-10.0, 10.0};
  c.knee_levels = {0.0};
  c.parabolic_readout = false;
  c.alpha = {0.5, 0.5, ScheduleShape::kConstant, 1.0};
  c.epsilon = {0.1, 0.1, ScheduleShape::kConstant, 1.0};
  c.gamma = 0.85;
  c.lambda = 0.0;
  c.q_init = 0.0;
  c.reward = {-1.0, 0.0, 0.0, 0.0, 0.0};
  c.random_mass = false;
  c.check.every = 0;
  c.check.keep_best = false;
  c.check.randomized = 0;
  c.planning.every = 0;  // the paper's update on its own experience only
  c.adapt_to_model = false;
  return c;
}

namespace {

Schedule readSchedule(FieldReader r, const Schedule& base) {
  Schedule s = base;
  s.start = r.number("start", base.start, 0.0);
  s.end = r.number("end", base.end, 0.0);
  s.shape = readEnum(r, "shape", kShapeNames, base.shape);
  s.over = r.number("over", base.over, 1e-9, 1.0);
  r.finish();
  return s;
}

GridAxisSpec readAxis(FieldReader r, const GridAxisSpec& base) {
  GridAxisSpec a;
  const bool explicit_edges = r.has("edges");
  const bool generated = r.has("bins") || r.has("range") || r.has("ratio");
  if (explicit_edges && generated) r.fail("edges", "give either edges or bins/range/ratio, not both");
  if (explicit_edges) {
    a.edges = r.numbers("edges");
  } else if (generated) {
    a.bins = static_cast<int>(r.integer("bins", base.bins > 0 ? base.bins : 2, 1, 4096));
    a.range = r.number("range", base.bins > 0 ? base.range : 1.0);
    a.ratio = r.number("ratio", base.bins > 0 ? base.ratio : 1.0);
  } else {
    a = base;
  }
  try {
    a.resolve();
  } catch (const std::invalid_argument& e) {
    r.fail(explicit_edges ? "edges" : "bins", e.what());
  }
  r.finish();
  return a;
}


// plant_options: the integrator and its steps.
PlantOptions readPlantOptions(FieldReader p, const PlantOptions& base) {
  PlantOptions o = base;
  o.substep = p.positive("substep", base.substep);
  o.integrator = p.choice("integrator", PlantOptions::integrators(), base.integrator);
  o.accuracy = p.positive("accuracy", base.accuracy);
  o.fixed_step = p.number("fixed_step", base.fixed_step, 0.0);
  p.finish();
  return o;
}

// state.mass: none, {edges} or {bins, min, max}.
void readMassAxis(FieldReader& s, const std::string& source, const TrainConfig& base, TrainConfig& c) {
  // `mass: none`: no trunk-mass axis (the default has one).
  const bool no_mass = s.has("mass") && s.raw("mass").IsScalar() && s.raw("mass").Scalar() == "none";
  if (no_mass) c.mass_axis = MassAxisSpec{};
  FieldReader m = no_mass ? FieldReader(YAML::Node(), source, s.path("mass")) : s.child("mass", true);
  if (m.has("edges")) {
    c.mass_axis = MassAxisSpec{};
    c.mass_axis.edges = m.numbers("edges");
  } else if (m.has("bins") || m.has("min") || m.has("max")) {
    c.mass_axis = MassAxisSpec{};
    c.mass_axis.bins = static_cast<int>(m.integer("bins", base.mass_axis.bins, 0, 4096));
    c.mass_axis.min = m.number("min", base.mass_axis.min);
    c.mass_axis.max = m.number("max", base.mass_axis.max);
  }
  try {
    c.mass_axis.resolve();
  } catch (const std::invalid_argument& e) {
    m.fail(m.has("edges") ? "edges" : "bins", e.what());
  }
  m.finish();
}

// state.previous_command: none, levels (a NaN edge, resolved once the levels are read)
// or {edges}.
void readPreviousCommand(FieldReader& s, const TrainConfig& base, TrainConfig& c) {
  if (!s.has("previous_command")) {
    c.previous_command_edges = base.previous_command_edges;
    return;
  }
  YAML::Node pc = s.raw("previous_command");
  if (pc.IsScalar() && pc.Scalar() == "none") {
    c.previous_command_edges.clear();
  } else if (pc.IsScalar() && pc.Scalar() == "levels") {
    c.previous_command_edges = {std::nan("")};  // resolved below, once the levels are read
  } else {
    FieldReader pr = s.child("previous_command");
    c.previous_command_edges = pr.numbers("edges");
    if (c.previous_command_edges.empty()) pr.fail("edges", "give at least one edge (or use 'none')");
    for (size_t i = 1; i < c.previous_command_edges.size(); ++i)
      if (!(c.previous_command_edges[i] > c.previous_command_edges[i - 1]))
        pr.fail("edges", "edges must be strictly ascending");
    pr.finish();
  }
}

// state: coordinates, the four axes, the mass axis, interpolation, previous command,
// eigen masses.
void readState(FieldReader s, const std::string& source, const TrainConfig& base, TrainConfig& c) {
  const std::string coords =
      s.choice("coordinates", {"angles", "modal", "eigen"}, coordinatesName(base.coordinates));
  c.coordinates = parseCoordinates(coords);
  // Changing the coordinates without giving the axes would silently reuse axes
  // cut for other quantities: refuse it.
  const bool changed = c.coordinates != base.coordinates;
  const auto& names = axisNames(c.coordinates);
  for (int i = 0; i < 4; ++i) {
    if (changed && !s.has(names[i]))
      s.fail(names[i], "missing: coordinates changed to '" + coords +
                           "', so every axis must be given");
    c.axes[i] = readAxis(s.child(names[i], true), base.axes[i]);
  }
  readMassAxis(s, source, base, c);
  const std::string kind = s.choice("interpolation", {"none", "multilinear", "quadratic"},
                                    base.interpolate ? interpolationName(base.interpolation) : "none");
  c.interpolate = kind != "none";
  c.interpolation = c.interpolate ? parseInterpolation(kind) : Interpolation::kMultilinear;
  readPreviousCommand(s, base, c);
  c.eigen_masses = s.numbers("eigen_masses", base.eigen_masses);
  for (double m : c.eigen_masses)
    if (!(m > 0)) s.fail("eigen_masses", "every mass must be > 0 kg");
  const size_t mass_bins = c.mass_axis.resolve().size() + 1;
  if (c.eigen_masses.size() > 1 && c.eigen_masses.size() != mass_bins)
    s.fail("eigen_masses", "give one mass or one per mass bin (" + std::to_string(mass_bins) + ")");
  s.finish();
}

// actions: the ankle and knee torque levels; then previous_command: levels resolved.
void readActions(FieldReader a, const TrainConfig& base, TrainConfig& c) {
  c.ankle_levels = a.numbers("ankle", base.ankle_levels);
  c.knee_levels = a.numbers("knee", base.knee_levels);
  if (c.ankle_levels.empty()) a.fail("ankle", "needs at least one torque level");
  if (c.knee_levels.empty()) a.fail("knee", "needs at least one torque level (0: passive)");
  if (c.ankle_levels.size() * c.knee_levels.size() > 1024)
    a.fail("ankle", "more than 1024 actions");
  c.parabolic_readout =
      a.choice("readout", {"greedy", "parabolic"}, base.parabolic_readout ? "parabolic" : "greedy") == "parabolic";
  a.finish();
  if (c.previous_command_edges.size() == 1 && std::isnan(c.previous_command_edges[0])) {
    // previous_command: levels: one bin per ankle level, cut midway between them.
    std::vector<double> lv = c.ankle_levels;
    std::sort(lv.begin(), lv.end());
    lv.erase(std::unique(lv.begin(), lv.end()), lv.end());
    c.previous_command_edges.clear();
    for (size_t i = 1; i < lv.size(); ++i) c.previous_command_edges.push_back(0.5 * (lv[i - 1] + lv[i]));
  }
}

// learning.planning.
PlanningSpec readPlanning(FieldReader pl, const PlanningSpec& base) {
  PlanningSpec p = base;
  p.every = pl.integer("every", base.every, 0, 1000000000L);
  p.sweeps = pl.integer("sweeps", base.sweeps, 1, 1000000L);
  p.alpha = readSchedule(pl.child("alpha", true), base.alpha);
  if (!(p.alpha.start > 0 && p.alpha.start <= 1) || p.alpha.end > 1)
    pl.fail("alpha", "alpha.start must be in (0, 1] and alpha.end <= 1");
  p.actuation = pl.boolean("actuation", base.actuation);
  p.push = pl.number("push", base.push, 0.0, 1.0);
  p.horizon = pl.integer("horizon", base.horizon, 1, 1000L);
  p.states = readEnum(pl, "states", kPlanningStatesNames, base.states);
  pl.finish();
  return p;
}

// learning: schedules, discount, trace, initial values and prior, planning.
void readLearning(FieldReader l, const TrainConfig& base, TrainConfig& c) {
  c.alpha = readSchedule(l.child("alpha", true), base.alpha);
  if (!(c.alpha.start >= 0 && c.alpha.start <= 1)) l.fail("alpha", "alpha.start must be in [0, 1]");
  if (c.alpha.end > 1) l.fail("alpha", "alpha.end must be <= 1");
  c.epsilon = readSchedule(l.child("epsilon", true), base.epsilon);
  if (c.epsilon.start > 1 || c.epsilon.end > 1) l.fail("epsilon", "epsilon must be in [0, 1]");
  c.gamma = l.number("gamma", base.gamma, 0.0, 1.0);
  c.lambda = l.number("lambda", base.lambda, 0.0, 1.0);
  c.q_init = l.number("q_init", base.q_init);
  c.prior = readEnum(l, "prior", kPriorNames, base.prior);
  c.prior_gain = readEnum(l, "prior_gain", kPriorGainNames, base.prior_gain);
  c.planning = readPlanning(l.child("planning", true), base.planning);
  l.finish();
}

// reward, failure, initial and trunk_mass: what an episode is.
void readEpisode(FieldReader& r, const TrainConfig& base, TrainConfig& c) {
  FieldReader w = r.child("reward", true);
  c.reward.failure = w.number("failure", base.reward.failure);
  c.reward.step = w.number("step", base.reward.step);
  c.reward.angle_cost = w.number("angle_cost", base.reward.angle_cost, 0.0);
  c.reward.rate_cost = w.number("rate_cost", base.reward.rate_cost, 0.0);
  c.reward.torque_cost = w.number("torque_cost", base.reward.torque_cost, 0.0);
  c.reward.torque_rate_cost = w.number("torque_rate_cost", base.reward.torque_rate_cost, 0.0);
  c.reward.rate_cost_lag_margin =
      w.choice("rate_cost_per_bin", {"none", "lag_margin"}, base.reward.rate_cost_lag_margin ? "lag_margin" : "none") ==
      "lag_margin";
  w.finish();

  FieldReader f = r.child("failure", true);
  c.failure.theta1 = f.positive("theta1", base.failure.theta1);
  c.failure.theta2 = f.positive("theta2", base.failure.theta2);
  f.finish();

  FieldReader i = r.child("initial", true);
  const char* names[4] = {"theta1", "theta2", "omega1", "omega2"};
  for (int k = 0; k < 4; ++k) c.initial[k] = i.number(names[k], base.initial[k], 0.0);
  i.finish();

  FieldReader m = r.child("trunk_mass", true);
  c.random_mass = m.boolean("random", base.random_mass);
  c.mass_min = m.positive("min", base.mass_min);
  c.mass_max = m.positive("max", base.mass_max);
  if (c.mass_max < c.mass_min) m.fail("max", "must be >= trunk_mass.min");
  m.finish();
}

// check: the greedy checks and keep-best.
void readCheck(FieldReader k, const TrainConfig& base, TrainConfig& c) {
  c.check.every = k.integer("every", base.check.every, 0);
  c.check.episodes = k.integer("episodes", base.check.episodes, 1);
  c.check.masses = k.numbers("masses", base.check.masses);
  for (double m : c.check.masses)
    if (!(m > 0)) k.fail("masses", "every mass must be > 0 kg");
  c.check.keep_best = k.boolean("keep_best", base.check.keep_best);
  c.check.randomized = k.integer("randomized", base.check.randomized, 0);
  c.check.amplitude_weight = k.number("amplitude_weight", base.check.amplitude_weight, 0.0);
  c.check.initial = k.boolean("initial", base.check.initial);
  if (c.check.keep_best && c.check.every == 0) k.fail("keep_best", "needs check.every > 0");
  k.finish();
}

EstimatorSpec readEstimator(FieldReader e, const EstimatorSpec& base) {
  EstimatorSpec x = base;
  x.kind = readEnum(e, "kind", kEstimatorNames, base.kind);
  x.sigma_theta = e.number("sigma_theta", base.sigma_theta, 0.0);
  x.sigma_omega = e.number("sigma_omega", base.sigma_omega, 0.0);
  x.sigma_torque = e.number("sigma_torque", base.sigma_torque, 0.0);
  x.sigma_push = e.number("sigma_push", base.sigma_push, 0.0);
  x.gate = e.number("gate", base.gate, 0.0);
  if (x.active() && !(x.sigma_theta > 0 || x.sigma_omega > 0))
    e.fail("sigma_theta", "the filter needs a sensor noise > 0 on angles or rates");
  e.finish();
  return x;
}

TrainConfig readTrainConfig(const YAML::Node& root, const std::string& source,
                            const TrainConfig& base = TrainConfig::defaults()) {
  FieldReader r(root, source);
  TrainConfig c = base;
  c.plant = readEnum(r, "plant", kPlantNames, base.plant);
  c.plant_options = readPlantOptions(r.child("plant_options", true), base.plant_options);
  c.dt = r.number("dt", base.dt, 0.0, 10.0);
  c.episodes = r.integer("episodes", base.episodes, 1, 1000000000L);
  c.max_steps = r.integer("max_steps", base.max_steps, 1, 100000000L);
  readState(r.child("state", true), source, base, c);
  readActions(r.child("actions", true), base, c);
  readLearning(r.child("learning", true), base, c);
  readEpisode(r, base, c);
  readCheck(r.child("check", true), base, c);
  c.randomize = readRandomize(r.child("randomize", true), base.randomize);
  c.estimator = readEstimator(r.child("estimator", true), base.estimator);
  c.adapt_to_model = r.boolean("adapt_to_model", base.adapt_to_model);
  c.progress_every = r.integer("progress_every", base.progress_every, 1);
  c.checkpoint_every = r.integer("checkpoint_every", base.checkpoint_every, 0);
  c.seed = r.integer("seed", base.seed, 0);
  r.finish();
  return c;
}

// Whether a model's ratio to what a value was written for moves it: more than 10 % off.
bool beyondWrittenFor(double ratio) { return std::fabs(ratio - 1.0) > 0.1; }

}  // namespace

TrainConfig adaptToModel(const TrainConfig& config, const BipedModel& model) {
  if (!config.adapt_to_model) return config;
  TrainConfig c = config;
  c.adapt_to_model = false;
  const double a = model.phase.trunk_mass_double_support, b = model.phase.trunk_mass_single_support;
  const double lo = std::min(a, b), hi = std::max(a, b), mid = 0.5 * (lo + hi);
  c.random_mass = true;
  c.mass_min = lo;
  c.mass_max = hi;
  c.check.masses = lo < hi ? std::vector<double>{lo, hi} : std::vector<double>{lo};
  if (c.mass_axis.enabled() && c.mass_axis.edges.empty()) {
    if (hi > lo) {
      const double margin = (hi - lo) / 6.0;
      c.mass_axis.min = lo - margin;
      c.mass_axis.max = hi + margin;
    } else {
      c.mass_axis = MassAxisSpec{};  // one phase mass: nothing to tell apart
    }
  }
  const double scale = model.ankle.torque_limit / 10.0;
  if (scale > 0 && scale != 1.0) {
    for (double& v : c.ankle_levels) v *= scale;
    // The torque costs are written for that motor too: the same share of its range
    // costs the same.
    c.reward.torque_cost /= scale * scale;
    c.reward.torque_rate_cost /= scale * scale;
  }
  if (c.coordinates == Coordinates::kEigen) {
    // The modes' ranges are written for a failure box that reaches about 0.081 rad along
    // every mode (the paper's model: 0.080–0.082 over 4–8.5 kg). Where the model's box
    // reaches more than 10 % farther or shorter along a mode (at the middle of its phase
    // masses), that mode's range follows it, so the grid spans the same share of the box.
    constexpr double kWrittenForExtent = 0.081;  // rad
    const Eigen::Vector4d e = eigenExtents(model, mid, c.failure.theta1, c.failure.theta2);
    for (int k = 0; k < 4; ++k) {
      GridAxisSpec& axis = c.axes[k];
      const double r = e[k] / kWrittenForExtent;
      if (axis.edges.empty() && axis.range > 0 && beyondWrittenFor(r)) axis.range *= r;
    }
  }
  // The lag and delay ranges are written for the paper's LQR margins at its middle
  // mass; another model's scale by its own (left as written within 10 %).
  constexpr double kWrittenForLag = 0.0106, kWrittenForDelay = 0.0087;  // s
  if (c.randomize.lag.active() || c.randomize.delay.active()) {
    const double dt = c.dt > 0 ? c.dt : model.control_dt;
    const LinearModel lin = designLinearization(model, mid);
    const Eigen::Matrix<double, 2, 4> K = LqrController::design(model, mid, dt).gain();
    auto follow = [](Interval& iv, double margin, double written) {
      const double r = margin / written;
      if (iv.active() && beyondWrittenFor(r)) iv = {iv.lo * r, iv.hi * r};
    };
    follow(c.randomize.lag, lagMargin(lin, K, dt), kWrittenForLag);
    follow(c.randomize.delay, delayMargin(lin, K, dt), kWrittenForDelay);
  }
  return c;
}

TrainConfig parseTrainConfig(const std::string& text, const std::string& source,
                             const std::vector<std::string>& overrides, const TrainConfig& base) {
  return readTrainConfig(io::parseYaml(text, source, overrides), source, base);
}

TrainConfig loadTrainConfig(const std::string& path, const std::vector<std::string>& overrides) {
  if (path.empty()) return readTrainConfig(io::parseYaml("", "(default config)", overrides),
                                           "(default config)");
  return readTrainConfig(io::loadYaml(path, overrides), path);
}

}  // namespace biped::learn
