#pragma once
// Evaluation of a controller by repeated episodes from random initial states: what
// biped evaluate, the training's greedy checks and the paper reproduction all
// measure, so their numbers mean the same thing. An episode is a success when it
// stays inside the failure bounds for the whole duration. Episode i's initial state
// depends only on (seed, i), so results do not depend on the number of threads.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "biped/plant/plant.h"
#include "biped/control/controller.h"
#include "biped/control/metrics.h"
#include "biped/control/trajectory.h"
#include "biped/model/biped_model.h"

namespace biped::learn {

struct EvalSpec {
  long episodes = 200;
  uint64_t seed = 1;
  double duration = 10.0;  // s per episode
  double dt = 0.02;        // s, control period
  State4 initial = State4::Constant(0.05);  // uniform in ± this, per component
  FailureBounds bounds;
  PlantKind plant = PlantKind::kSimbody;
  PlantOptions plant_options;
  double trunk_mass = 0.0;  // kg held constant; 0: the model's own schedule
  int threads = 1;
  uint64_t purpose = 2;     // random stream purpose (learn/rng.h); checks use their own
  // Called with (episodes finished so far, episodes), from any worker thread
  // (progress display); empty: none.
  std::function<void(long, long)> on_episode;
  // Throws InputError naming the field out of range.
  void validate() const;
};

struct EpisodeOutcome {
  State4 x0 = State4::Zero();
  long steps = 0;        // control steps survived
  bool success = false;  // all of them, inside the bounds
  double amplitude_theta1 = 0.0, amplitude_theta2 = 0.0;  // rad, successes only
};

struct EvalResult {
  long episodes = 0;
  long successes = 0;
  double success_rate = 0.0;
  double mean_balance_time = 0.0;  // s, time to failure (the full duration on success)
  // Residual limit-cycle amplitude (control/metrics.h limitCycleAmplitude, last half
  // of the run), mean over the successful episodes; NaN when none succeeded.
  double amplitude_theta1 = 0.0, amplitude_theta2 = 0.0;
  long longest_steps = 0;
  long best_episode = -1;  // longest, ties broken by the smaller amplitude
  std::vector<EpisodeOutcome> outcomes;
};

// Runs spec.episodes episodes, each worker thread on its own clone of `prototype`.
EvalResult evaluateController(const BipedModel& model, const Controller& prototype,
                              const EvalSpec& spec);

// Re-runs episode `index` of `spec` and returns its trajectory (up to and including
// the first state outside the bounds).
Trajectory evaluationEpisode(const BipedModel& model, Controller& controller, const EvalSpec& spec,
                             long index);

// The initial state of evaluation episode `index`.
State4 evaluationStart(const EvalSpec& spec, long index);

}  // namespace biped::learn
