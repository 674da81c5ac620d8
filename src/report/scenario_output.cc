#include "biped/report/scenario_output.h"

#include <algorithm>
#include <cmath>

#include "biped/io/atomic_file.h"

namespace biped::report {

void writeRunPlots(const scenario::RunResult& r, const scenario::ScenarioSpec& spec,
                   const BipedModel& plant_model, const std::string& dir, const std::string& what) {
  PlotBounds b;
  b.theta1 = spec.bounds.theta1;
  b.theta2 = spec.bounds.theta2;
  b.torque_limit1 = plant_model.ankle.torque_limit;
  b.torque_limit2 = plant_model.knee.torque_limit;
  for (size_t i = 0; i < spec.pushes.size() && i < r.push_times.size(); ++i)
    b.events.push_back({r.push_times[i], spec.pushes[i].is_torque ? "torque pulse" : "push"});
  writeTrajectoryPlots(plotData(r.trajectory), dir, what, b);
}

io::Json metricsJson(const scenario::RunMetrics& m) {
  io::Json j = io::Json::object();
  j.set("survived", m.survived);
  j.set("time_to_failure", m.time_to_failure ? io::Json(*m.time_to_failure) : io::Json());
  j.set("failure", m.failure);
  j.set("balance_time", m.balance_time);
  j.set("duration", m.duration);
  j.set("peak_theta1", m.peak_theta1);
  j.set("peak_theta2", m.peak_theta2);
  j.set("rms_theta1", m.rms_theta1);
  j.set("rms_theta2", m.rms_theta2);
  j.set("limit_cycle_theta1", m.limit_cycle_theta1);
  j.set("limit_cycle_theta2", m.limit_cycle_theta2);
  j.set("control_effort_rms", m.control_effort_rms);
  j.set("peak_torque", m.peak_torque);
  io::Json x = io::Json::array();
  for (int i = 0; i < 4; ++i) x.push(m.initial[i]);
  j.set("initial", x);
  j.set("seed", std::to_string(m.seed));
  return j;
}

io::Json batchJson(const std::vector<scenario::RunResult>& runs, uint64_t seed) {
  io::Json j = runs.empty() ? io::Json::object() : metricsJson(runs.front().metrics);
  // Means over every run, except the limit cycle: over the survivors only (a fallen
  // run has none), null when none survived — the definition evaluate uses.
  int alive = 0;
  double bt = 0, p1 = 0, p2 = 0, lc1 = 0, lc2 = 0, eff = 0;
  for (const auto& r : runs) {
    alive += r.metrics.survived;
    bt += r.metrics.balance_time;
    p1 += r.metrics.peak_theta1;
    p2 += r.metrics.peak_theta2;
    if (r.metrics.survived) {
      lc1 += r.metrics.limit_cycle_theta1;
      lc2 += r.metrics.limit_cycle_theta2;
    }
    eff += r.metrics.control_effort_rms;
  }
  const double n = static_cast<double>(std::max<size_t>(1, runs.size()));
  const double ns = alive > 0 ? alive : NAN;
  j.set("trajectory_run", 0);
  j.set("runs", static_cast<long>(runs.size()));
  j.set("batch_seed", std::to_string(seed));
  j.set("survivors", alive);
  j.set("survival_rate", alive / n);
  j.set("mean_balance_time", bt / n);
  j.set("mean_peak_theta1", p1 / n);
  j.set("mean_peak_theta2", p2 / n);
  j.set("mean_limit_cycle_theta1", lc1 / ns);
  j.set("mean_limit_cycle_theta2", lc2 / ns);
  j.set("mean_control_effort_rms", eff / n);
  io::Json rows = io::Json::array();
  for (const auto& r : runs) {
    io::Json row = io::Json::object();
    row.set("seed", std::to_string(r.metrics.seed));
    row.set("survived", r.metrics.survived);
    row.set("balance_time", r.metrics.balance_time);
    row.set("peak_theta1", r.metrics.peak_theta1);
    row.set("peak_theta2", r.metrics.peak_theta2);
    rows.push(row);
  }
  j.set("per_run", rows);
  return j;
}


io::Json writeScenario(const std::string& dir, const std::vector<scenario::RunResult>& results,
                       const scenario::ScenarioSpec& spec, const BipedModel& plant_model,
                       const ScenarioRunInfo& info) {
  io::ensureDirectory(dir);
  io::Json metrics = info.runs >= 1 ? batchJson(results, info.seed) : metricsJson(results.front().metrics);
  metrics.set("scenario", info.scenario);
  metrics.set("controller", info.controller);
  metrics.set("plant", info.plant);
  metrics.set("dt", info.dt);
  metrics.set("model_hash", info.model_hash);
  metrics.set("plant_model_hash", info.plant_model_hash);
  const auto& first = results.front();
  first.trajectory.writeCsv(io::joinPath(dir, "trajectory.csv"));
  writeRunPlots(first, spec, plant_model, dir, info.scenario + ", " + info.controller + " on " + info.plant);
  io::writeFileAtomic(io::joinPath(dir, "scenario.yaml"), info.scenario_yaml);
  io::writeFileAtomic(io::joinPath(dir, "metrics.json"), metrics.dump(2) + "\n");
  return metrics;
}

}  // namespace biped::report
