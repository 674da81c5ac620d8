#pragma once
// The output layer of scenarios (scenario/runner.h): metrics as JSON ("survived" first;
// a batch adds "runs", "survival_rate" and means; docs/formats.md, scenario outputs),
// the trajectory CSV of run 0 and its pictures (phase portraits, stacked time series
// with the run's pushes).
#include <cstdint>
#include <string>
#include <vector>

#include "biped/io/json.h"
#include "biped/report/plots.h"
#include "biped/scenario/runner.h"
#include "biped/scenario/scenario_spec.h"

namespace biped::report {

// DIR/phase_theta1.svg, DIR/phase_theta2.svg, DIR/time_series.svg of one run.
void writeRunPlots(const scenario::RunResult& r, const scenario::ScenarioSpec& spec,
                   const BipedModel& plant_model, const std::string& dir, const std::string& what);

// One run's metrics.
io::Json metricsJson(const scenario::RunMetrics& m);
// A batch: run 0's metrics at the top level (it is trajectory.csv), then "runs",
// "survival_rate", means, and one compact row per run.
io::Json batchJson(const std::vector<scenario::RunResult>& runs, uint64_t seed);

// What a scenario directory records about how it was made.
struct ScenarioRunInfo {
  std::string scenario, controller, plant;  // names
  std::string model_hash, plant_model_hash;
  std::string scenario_yaml;  // the resolved scenario file
  double dt = 0.0;            // s, control period
  int runs = 0;               // 0: a single run; N: a randomized batch
  uint64_t seed = 0;
};
// DIR/trajectory.csv (run 0), metrics.json, scenario.yaml and the pictures; returns
// the metrics written.
io::Json writeScenario(const std::string& dir, const std::vector<scenario::RunResult>& results,
                       const scenario::ScenarioSpec& spec, const BipedModel& plant_model,
                       const ScenarioRunInfo& info);

}  // namespace biped::report
