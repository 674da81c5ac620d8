#include "biped/scenario/scenario_plots.h"

namespace biped::scenario {

report::TrajectoryData plotData(const Trajectory& t) {
  report::TrajectoryData d;
  d.t = t.column(0);
  d.theta1 = t.column(1);
  d.theta2 = t.column(2);
  d.omega1 = t.column(3);
  d.omega2 = t.column(4);
  d.tau1 = t.column(5);
  d.tau2 = t.column(6);
  d.trunk_mass = t.column(7);
  // The last row holds the final state and no torque: repeat the previous torque so
  // the torque trace does not drop to zero at the end.
  if (d.tau1.size() >= 2) {
    d.tau1.back() = d.tau1[d.tau1.size() - 2];
    d.tau2.back() = d.tau2[d.tau2.size() - 2];
  }
  return d;
}

void writeRunPlots(const RunResult& r, const ScenarioSpec& spec, const BipedModel& plant_model,
                   const std::string& dir, const std::string& what) {
  report::PlotBounds b;
  b.theta1 = spec.fail_theta1;
  b.theta2 = spec.fail_theta2;
  b.torque_limit1 = plant_model.ankle.torque_limit;
  b.torque_limit2 = plant_model.knee.torque_limit;
  for (size_t i = 0; i < spec.pushes.size() && i < r.push_times.size(); ++i)
    b.events.push_back({r.push_times[i], spec.pushes[i].is_torque ? "torque pulse" : "push"});
  report::writeTrajectoryPlots(plotData(r.trajectory), dir, what, b);
}

}  // namespace biped::scenario
