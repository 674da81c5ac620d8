#pragma once
// The output layer of `biped evaluate` (learn/evaluator.h): the result JSON (keys in
// docs/formats.md) and the pictures of one episode (its trajectory CSV, phase
// portraits and time series).
#include <string>

#include "biped/control/trajectory.h"
#include "biped/io/json.h"
#include "biped/learn/evaluator.h"
#include "biped/report/plots.h"

namespace biped::report {

// What the JSON records about what was evaluated.
struct EvaluationInfo {
  std::string controller;  // "lqr", "none" or the policy file
  std::string model;       // model file
  std::string model_hash;
  double trunk_mass = 0.0;  // kg at t = 0 (the schedule's, or the --set value)
};

// {"success_rate", "mean_balance_time", "amplitude_theta1", "amplitude_theta2",
//  "episodes", ...}; amplitudes null when no episode succeeded.
io::Json evaluationJson(const learn::EvalResult& r, const learn::EvalSpec& spec, const EvaluationInfo& info);

// DIR/trajectory.csv (and `meta` beside it as trajectory.meta.json), DIR/phase_theta1.svg,
// DIR/phase_theta2.svg, DIR/time_series.svg.
void writeEpisode(const std::string& dir, const Trajectory& t, const std::string& what,
                  const PlotBounds& b = {}, const io::Json& meta = io::Json::object());

}  // namespace biped::report
