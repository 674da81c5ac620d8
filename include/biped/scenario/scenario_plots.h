#pragma once
// The pictures of a scenario run: phase portraits and the stacked time series of
// angles, applied torque and carried trunk mass, with the scenario's failure bounds
// and the plant's torque limits drawn in.
#include <string>

#include "biped/control/trajectory.h"
#include "biped/report/plots.h"
#include "biped/scenario/runner.h"
#include "biped/scenario/scenario_spec.h"

namespace biped::scenario {

report::TrajectoryData plotData(const Trajectory& t);

// Writes DIR/phase_theta1.svg, DIR/phase_theta2.svg and DIR/time_series.svg, the
// run's pushes marked at the times they happened.
void writeRunPlots(const RunResult& r, const ScenarioSpec& spec, const BipedModel& plant_model,
                   const std::string& dir, const std::string& what);

}  // namespace biped::scenario
