#pragma once
// Everything that defines one tabular Q-learning run, as a plain struct with one
// reader (YAML through io::FieldReader: unknown keys refused, errors name file, line
// and key) and one writer (the fully resolved YAML that train writes to config.yaml).
// TrainConfig::defaults() is the project's default configuration (the struct's own
// member initializers are neutral: no episodes, no randomization); the file
// models/training/default.yaml spells the defaults out and a test keeps the two equal.
#include <array>
#include <string>
#include <vector>

#include "biped/control/metrics.h"
#include "biped/learn/estimator.h"
#include "biped/learn/randomize.h"
#include "biped/learn/state_grid.h"
#include "biped/plant/plant.h"

namespace biped::learn {

// The closed choices of a training config, as enums; the YAML reader and writer map
// them to and from the config file's words (the names below).
enum class ScheduleShape { kLinear, kExponential, kConstant };
enum class Prior { kNone, kLqr };
enum class PriorGain { kPerBin, kLagMargin, kMidMass };
const char* shapeName(ScheduleShape s);  // linear | exponential | constant
const char* priorName(Prior p);          // none | lqr
const char* priorGainName(PriorGain g);  // per_bin | lag_margin | mid_mass

// A value that moves from `start` to `end` over the first `over` fraction of the
// training episodes, then stays at `end`.
struct Schedule {
  double start = 0.0;
  double end = 0.0;
  ScheduleShape shape = ScheduleShape::kExponential;  // exponential: geometric
  double over = 1.0;                  // fraction of the episodes, (0, 1]
  double at(double progress) const;   // progress = episode / episodes in [0, 1]
};

// r per step: `step` − angle_cost (θ1² + θ2²) − rate_cost (ω1² + ω2²) − torque_cost τ1²
// − torque_rate_cost (τ1 − τ1,prev)² (true state after the step, commanded torques);
// `failure` instead on the step that leaves the bounds. The paper: failure −1,
// everything else 0.
struct RewardSpec {
  double failure = -1.0;
  double step = 0.0;
  double angle_cost = 0.0;   // 1/rad² per step
  double rate_cost = 0.0;    // s²/rad² per step
  double torque_cost = 0.0;  // 1/(N m)² per step
  double torque_rate_cost = 0.0;  // 1/(N m)² per step, on the change of the command
  // Each trunk-mass bin's rate cost raised by the factor that gives the LQR of these
  // costs at the bin's mass the linear lag margin of the mid-mass design (the rule of
  // learning.prior_gain: lag_margin, applied to what the table learns, not to its
  // initial values): a reward that asks for the damping a lagging motor needs.
  bool rate_cost_lag_margin = false;
};

// Greedy checks of the table during training, on the training plant: `episodes`
// episodes of `max_steps` from the initial box at each mass. With keep_best the
// written policy is the checked table with the highest mean success (validation,
// with random streams apart from training and from evaluate's).
// `randomized` > 0 adds that many episodes on randomized plants (the randomize:
// section at full width, drawn from validation streams apart from training's), so the
// kept table is the one that balances the varied plants best, not only the nominal one.
struct CheckSpec {
  long every = 0;  // episodes between checks; 0: none
  long episodes = 50;
  std::vector<double> masses;  // kg; empty: the model's schedule
  bool keep_best = false;
  long randomized = 0;
  // The score also prefers a small residual limit cycle: score −= this × the mean
  // amplitude (rad) of the nominal-mass successes (0: success only).
  double amplitude_weight = 0.0;
  // Also check the starting table (episode 0: the prior, or q_init) before training,
  // so keep-best can keep it when no trained table checks better.
  bool initial = false;
};

// Planning updates (Dyna-style, on the known model): the Q-learning update applied to
// transitions simulated on the training plant, one control step from the state of every
// table row (its node or box centre, or a state drawn in its cell) under every action,
// the trunk mass drawn within the row's mass bin. A sweep visits every (row, action) once, in row order (each update
// reads the values the sweep has already written).
enum class PlanningStates {
  kNodes,    // the row's own node (box centre), the update on that row alone
  kSampled,  // a state drawn uniformly in the row's cell, the update through its features
  // A state drawn as for kSampled, but each row's update is toward the average of the
  // sweep's targets weighted by how much each sample reads the row, every target taken
  // from the table as it was before the sweep: an averager (each new value a weighted
  // mean of targets), so the sweep cannot push a value above the largest target. The
  // sampled update is semi-gradient: off the policy's own state distribution its
  // values can run away (they do on the default grid: upright's value grows to 10^5
  // where every reward is <= 0, and only the values' differences still balance).
  kAveraged,
};
const char* planningStatesName(PlanningStates s);  // nodes | sampled | averaged
struct PlanningSpec {
  PlanningStates states = PlanningStates::kSampled;
  long every = 0;       // episodes between sweeps, the first before episode 0; 0: none
  long sweeps = 1;      // sweeps each time
  Schedule alpha{0.5, 0.5, ScheduleShape::kConstant, 1.0};  // step size of the planning updates over the episodes
  // Each row's transitions under a delay and a lag drawn from randomize.delay and
  // randomize.lag, the actuator holding what the table commands at that state before
  // the step (a loop already running), so the values learn that a command acts late.
  // The lag is stepped as the dead time that gives the step the same torque impulse,
  // T (1 − e^(−dt/T)): one twin step per action, where the lag itself takes up to 8.
  bool actuation = false;
  // The share of rows whose step has a push acting over the whole step: a trunk force
  // of ±(an impulse drawn from randomize.push.impulse) / randomize.push.duration, so the
  // values learn that a push may still be acting (0: none).
  double push = 0.0;
  // Control steps per backup (averaged only): after the action, the table's own command
  // (as read before the sweep) for horizon − 1 more steps, their discounted rewards, then
  // γ^horizon times the value read there. One read of the grid per `horizon` steps of
  // motion instead of one per step.
  long horizon = 1;
  bool active() const { return every > 0 && sweeps > 0; }
};

struct TrainConfig {
  // Plant the learner trains against (any makePlant backend).
  PlantKind plant = PlantKind::kAnalytic;
  PlantOptions plant_options;
  double dt = 0.0;       // s, control period; 0: the model's control_dt
  long episodes = 0;
  long max_steps = 0;    // per episode (then truncated, bootstrapped: not a failure)

  Coordinates coordinates = Coordinates::kModal;
  std::array<GridAxisSpec, 4> axes;
  bool interpolate = false;  // Q between the grid's nodes (state_grid.h)
  Interpolation interpolation = Interpolation::kMultilinear;  // how, when interpolating
  // Previous ankle command as a table dimension: bins cut at these torques (N m);
  // empty: none. `previous_command: levels` in YAML cuts midway between the levels.
  std::vector<double> previous_command_edges;
  MassAxisSpec mass_axis;  // optional table dimension: the carried trunk mass
  // Eigen coordinates: the trunk masses (kg) the linearization is taken at, one per
  // mass bin or a single one; empty: the mass-bin centres, or without a mass axis the
  // middle of the training mass range (random_mass) or the model's trunk mass.
  std::vector<double> eigen_masses;

  std::vector<double> ankle_levels;  // N m, the action set is ankle × knee levels
  std::vector<double> knee_levels = {0.0};
  // The command the table gives: its greedy level, or that level refined to the vertex
  // of the parabola through the values of the two neighbouring ankle levels.
  bool parabolic_readout = false;

  Schedule alpha, epsilon;
  double gamma = 0.95;
  double lambda = 0.0;  // Watkins Q(λ) trace decay; 0: the paper's one-step update
  double q_init = 0.0;  // initial value of every Q entry
  // kLqr: initial values from the discounted LQR of the reward's own quadratic costs on
  // the controller's model, Q0(x, a) = r(x, a) + γ V(x'), added to q_init (a prior the
  // learning then corrects); kNone: q_init everywhere.
  Prior prior = Prior::kNone;
  // Which gain each trunk-mass bin's LQR prior is designed for (learning.prior_gain):
  // kPerBin: the LQR of the bin's own mass with the reward's torque cost;
  // kLagMargin: the same with the rate cost of its design raised (by bisection, a
  // factor up to 10⁴: more damping) until the gain's linear lag margin at the bin's mass
  // (actuation_margin.h, the twin linearized at upright) is at least that of the
  // mid-mass design there (a larger torque cost gives less margin on this plant), or the
  // mid-mass design itself where no factor reaches it (`biped train` warns);
  // kMidMass: every bin's prior is the mid-mass design (what LQR uses). Without a mass
  // axis all three are the same.
  PriorGain prior_gain = PriorGain::kPerBin;
  PlanningSpec planning;  // learning.planning

  RewardSpec reward;
  FailureBounds failure;
  State4 initial = State4::Constant(0.05);  // uniform in ± this, per component

  // Trunk mass per episode: uniform in [mass_min, mass_max] kg when random_mass,
  // else the model's own schedule.
  bool random_mass = false;
  double mass_min = 4.0, mass_max = 8.5;

  // Per-episode variation of the training plant (randomize.h); the controller's model
  // (the one the table's coordinates and the estimator use) stays the given one.
  RandomizeSpec randomize;
  // A state estimator in front of the table, in training and wherever the policy runs.
  EstimatorSpec estimator;

  // The recipe follows the robot (adaptToModel): the trunk-mass range and the check
  // masses become the model's two phase masses, the mass axis that range widened by a
  // sixth of it on each side, the ankle levels (written for a 10 N m motor) scale
  // with the model's ankle torque limit and the torque costs with its inverse square,
  // in eigen coordinates each mode's range (written for a failure box reaching 0.081
  // rad along it) follows how far the model's failure box reaches along that mode, and
  // the drawn lag and delay (written for the paper's LQR margins) follow the model's
  // LQR margins (these two where that is more than 10 % off). False: the values as given.
  bool adapt_to_model = false;

  CheckSpec check;
  long progress_every = 100;   // episodes per progress.csv row
  long checkpoint_every = 0;   // episodes between checkpoints; 0: none
  long seed = 0;               // the run's seed (train --seed sets it)

  // Throws InputError naming the field at fault (`source`: the config's name). The YAML
  // reader and the Trainer call it, so a config built in code is checked too.
  void validate(const std::string& source = "training config") const;

  static TrainConfig defaults();  // the project's best working configuration
  static TrainConfig paper();     // the paper's configuration (Table 1, ±10 N m, ...)
};

// `config` with adapt_to_model resolved against `model` (then false): what a Trainer
// trains with and config.yaml records. Unchanged when adapt_to_model is false.
TrainConfig adaptToModel(const TrainConfig& config, const BipedModel& model);

// Reads a config document's text (`source` names it in errors) with --set overrides;
// every absent key takes the value of `base`.
TrainConfig parseTrainConfig(const std::string& text, const std::string& source,
                             const std::vector<std::string>& overrides = {},
                             const TrainConfig& base = TrainConfig::defaults());
// Loads `path` (empty: no file, only the overrides on the defaults) with --set
// PATH=VALUE overrides applied to the YAML before reading.
TrainConfig loadTrainConfig(const std::string& path, const std::vector<std::string>& overrides = {});
// The fully resolved YAML; reading it back gives the same config.
std::string trainConfigToYaml(const TrainConfig& c, const std::string& header_comment = "");

}  // namespace biped::learn
