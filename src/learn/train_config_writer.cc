// The training config's writer: the YAML config.yaml and checkpoints record, which
// loadTrainConfig reads back to the same config.
#include <sstream>

#include "biped/io/csv.h"
#include "biped/learn/train_config.h"
#include "io/yaml_fields.h"
#include "learn/randomize_yaml.h"

namespace biped::learn {

using io::formatDouble;

namespace {

// A YAML flow list of the numbers as formatDouble writes them.
std::string list(const std::vector<double>& v) {
  std::string s = "[";
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + formatDouble(v[i]);
  return s + "]";
}

// state: (the coordinates and every axis, as the reader reads them).
void writeState(std::ostream& o, const TrainConfig& c) {
  auto f = [](double v) { return formatDouble(v); };
  o << "state:\n";
  o << "  coordinates: " << coordinatesName(c.coordinates) << "    # angles | modal | eigen\n";
  const auto& names = axisNames(c.coordinates);
  for (int i = 0; i < 4; ++i) {
    const auto& a = c.axes[i];
    o << "  " << names[i] << ": ";
    if (a.bins > 0)
      o << "{bins: " << a.bins << ", range: " << f(a.range) << ", ratio: " << f(a.ratio) << "}\n";
    else
      o << "{edges: " << list(a.edges) << "}\n";
  }
  if (c.mass_axis.bins > 1)
    o << "  mass: {bins: " << c.mass_axis.bins << ", min: " << f(c.mass_axis.min)
      << ", max: " << f(c.mass_axis.max) << "}\n";
  else if (!c.mass_axis.edges.empty())
    o << "  mass: {edges: " << list(c.mass_axis.edges) << "}\n";
  else
    o << "  mass: none            # none | {bins, min, max} | {edges} (kg)\n";
  if (!c.eigen_masses.empty()) o << "  eigen_masses: " << list(c.eigen_masses) << "   # kg\n";
  o << "  interpolation: "
    << (c.interpolate ? interpolationName(c.interpolation) : "none")
    << "   # none | multilinear | quadratic\n";
  if (c.previous_command_edges.empty())
    o << "  previous_command: none\n";
  else
    o << "  previous_command: {edges: " << list(c.previous_command_edges) << "}   # N m\n";
}

// actions: and learning:.
void writeLearning(std::ostream& o, const TrainConfig& c) {
  auto f = [](double v) { return formatDouble(v); };
  o << "actions:                 # N m; the action set is ankle x knee\n";
  o << "  ankle: " << list(c.ankle_levels) << "\n";
  o << "  knee: " << list(c.knee_levels) << "\n";
  o << "  readout: " << (c.parabolic_readout ? "parabolic" : "greedy") << "\n";
  auto sched = [&](const char* name, const Schedule& s) {
    o << "  " << name << ": {start: " << f(s.start) << ", end: " << f(s.end) << ", shape: " << shapeName(s.shape)
      << ", over: " << f(s.over) << "}\n";
  };
  o << "learning:\n";
  sched("alpha", c.alpha);
  sched("epsilon", c.epsilon);
  o << "  gamma: " << f(c.gamma) << "\n";
  o << "  lambda: " << f(c.lambda) << "            # Watkins Q(lambda); 0: one-step Q-learning\n";
  o << "  q_init: " << f(c.q_init) << "\n";
  o << "  prior: " << priorName(c.prior) << "             # none | lqr\n";
  o << "  prior_gain: " << priorGainName(c.prior_gain) << "   # per_bin | lag_margin | mid_mass\n";
  o << "  planning: {every: " << c.planning.every << ", sweeps: " << c.planning.sweeps
    << ", alpha: {start: " << f(c.planning.alpha.start) << ", end: " << f(c.planning.alpha.end)
    << ", shape: " << shapeName(c.planning.alpha.shape) << ", over: " << f(c.planning.alpha.over) << "}"
    << ", states: " << planningStatesName(c.planning.states)
    << ", actuation: " << (c.planning.actuation ? "true" : "false") << ", push: " << f(c.planning.push)
    << ", horizon: " << c.planning.horizon
    << "}   # sweeps on the model: episodes between (0: none), sweeps each, step size, states, delay and lag, share of rows pushed\n";
}

// reward, failure, initial, trunk_mass and check.
void writeEpisode(std::ostream& o, const TrainConfig& c) {
  auto f = [](double v) { return formatDouble(v); };
  o << "reward: {failure: " << f(c.reward.failure) << ", step: " << f(c.reward.step)
    << ", angle_cost: " << f(c.reward.angle_cost) << ", rate_cost: " << f(c.reward.rate_cost)
    << ", torque_cost: " << f(c.reward.torque_cost) << ", torque_rate_cost: " << f(c.reward.torque_rate_cost)
    << (c.reward.rate_cost_lag_margin ? ", rate_cost_per_bin: lag_margin" : "") << "}\n";
  o << "failure: {theta1: " << f(c.failure.theta1) << ", theta2: " << f(c.failure.theta2)
    << "}   # rad\n";
  o << "initial: {theta1: " << f(c.initial[0]) << ", theta2: " << f(c.initial[1])
    << ", omega1: " << f(c.initial[2]) << ", omega2: " << f(c.initial[3])
    << "}   # uniform in +-, rad and rad/s\n";
  o << "trunk_mass: {random: " << (c.random_mass ? "true" : "false") << ", min: " << f(c.mass_min)
    << ", max: " << f(c.mass_max) << "}   # kg per episode\n";
  o << "check: {every: " << c.check.every << ", episodes: " << c.check.episodes
    << ", masses: " << list(c.check.masses) << ", keep_best: " << (c.check.keep_best ? "true" : "false")
    << ", randomized: " << c.check.randomized << ", amplitude_weight: " << io::formatDouble(c.check.amplitude_weight)
    << ", initial: " << (c.check.initial ? "true" : "false")
    << "}   # score: success - amplitude_weight x residual amplitude (rad)\n";
}

}  // namespace

std::string trainConfigToYaml(const TrainConfig& c, const std::string& header_comment) {
  std::ostringstream o;
  o << io::yamlComment(header_comment);
  auto f = [](double v) { return formatDouble(v); };
  o << "plant: " << plantKindName(c.plant) << "              # training plant: analytic (twin) | simbody\n";
  o << "plant_options: {substep: " << f(c.plant_options.substep)
    << ", integrator: " << c.plant_options.integrator << ", accuracy: " << f(c.plant_options.accuracy)
    << ", fixed_step: " << f(c.plant_options.fixed_step) << "}\n";
  o << "dt: " << f(c.dt) << "                  # s, control period (0: the model's control_dt)\n";
  o << "episodes: " << c.episodes << "\n";
  o << "max_steps: " << c.max_steps << "           # control steps per episode\n";
  writeState(o, c);
  writeLearning(o, c);
  writeEpisode(o, c);
  o << "randomize:\n" << randomizeToYaml(c.randomize, "  ");
  o << "estimator: {kind: " << estimatorKindName(c.estimator.kind) << ", sigma_theta: " << f(c.estimator.sigma_theta)
    << ", sigma_omega: " << f(c.estimator.sigma_omega) << ", sigma_torque: " << f(c.estimator.sigma_torque)
    << ", sigma_push: " << f(c.estimator.sigma_push) << ", gate: " << f(c.estimator.gate) << "}\n";
  o << "adapt_to_model: " << (c.adapt_to_model ? "true" : "false")
    << "   # trunk-mass range, mass axis, check masses, torque levels from the model\n";
  o << "progress_every: " << c.progress_every << "\n";
  o << "checkpoint_every: " << c.checkpoint_every << "\n";
  o << "seed: " << c.seed << "\n";
  return o.str();
}

}  // namespace biped::learn
