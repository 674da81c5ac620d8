#pragma once
// Runs a scenario: one controller on one plant, with the scenario's phase sequence,
// pushes, sensor noise, actuation delay/lag/noise and model mismatch applied between
// them. The controller sees only the (noisy) measurement and the trunk mass its own
// model predicts; the plant is built from the mismatched model. Every random draw
// comes from the run's seed, so one seed gives the same bytes on any thread.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "biped/control/controller.h"
#include "biped/control/episode.h"
#include "biped/control/trajectory.h"
#include "biped/plant/plant.h"
#include "biped/scenario/scenario_spec.h"

namespace biped::scenario {

struct RunOptions {
  PlantKind plant_kind = PlantKind::kSimbody;
  PlantOptions plant_options;
  // Batches and the robustness benchmark call this with (runs finished so far, runs),
  // from any worker thread (progress display); empty: none.
  std::function<void(long, long)> on_run;
};

// What every scenario table reports (control/metrics.h definitions).
struct RunMetrics {
  uint64_t seed = 0;
  State4 initial = State4::Zero();
  bool survived = false;
  double duration = 0.0;                  // s, the scenario's
  double balance_time = 0.0;              // s until failure (or the whole duration)
  std::optional<double> time_to_failure;  // s; empty when it survived
  std::string failure;                    // "" | "theta1" | "theta2" | "simulation: ..."
  double peak_theta1 = 0.0, peak_theta2 = 0.0;  // rad, max |θ|
  double rms_theta1 = 0.0, rms_theta2 = 0.0;    // rad
  double limit_cycle_theta1 = 0.0, limit_cycle_theta2 = 0.0;  // rad, last half; NaN if it fell
  double control_effort_rms = 0.0;  // N m, RMS of the applied |τ| over the run
  double peak_torque = 0.0;         // N m, max applied |τ1|, |τ2|
};

struct RunResult {
  Trajectory trajectory;  // true state, applied torque (step average), carried mass
  RunMetrics metrics;
  std::vector<double> push_times;  // s, when each of spec.pushes started in this run
};

// The episode of one run (control/episode.h): the plant from `plant_model` with the
// scenario's mismatch, its phase schedule carried, the controller's told, its noise,
// actuation and pushes; with `randomize` the start and push times drawn from `seed`.
// The start state goes to *x0.
EpisodeSpec episodeSpec(const ScenarioSpec& spec, const BipedModel& controller_model,
                        const BipedModel& plant_model, uint64_t seed, bool randomize,
                        const RunOptions& options, State4* x0);
// The run's sensor and torque noise streams (one each, from `seed`).
NoiseStreams noiseStreams(uint64_t seed);

// One run. `controller_model` is what the controller was designed on (its phase
// masses give the mass it is told); `plant_model` is the robot (the scenario's
// mismatch is applied on top of it). With `randomize`, the initial state and push
// times vary within spec.randomize, drawn from `seed`; noise is always drawn from it.
RunResult runScenario(const ScenarioSpec& spec, const BipedModel& controller_model,
                      const BipedModel& plant_model, Controller& controller, uint64_t seed,
                      bool randomize, const RunOptions& options = {});

// Calls job(i, controller) for i in [0, n) on up to `threads` threads, each with its
// own clone of `prototype`; rethrows the first exception after all threads end.
void parallelRuns(int n, int threads, const Controller& prototype,
                  const std::function<void(int, Controller&)>& job);

// `runs` randomized runs; run i uses runSeed(seed, i). Keeps the trajectory of run 0
// only (the others' are emptied to save memory).
std::vector<RunResult> runBatch(const ScenarioSpec& spec, const BipedModel& controller_model,
                                const BipedModel& plant_model, const Controller& prototype,
                                int runs, uint64_t seed, int threads, const RunOptions& options = {});

uint64_t runSeed(uint64_t seed, uint64_t index);

}  // namespace biped::scenario
