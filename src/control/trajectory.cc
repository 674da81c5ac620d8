#include "biped/control/trajectory.h"

#include <cmath>

#include "biped/control/controller.h"
#include "biped/control/episode.h"
#include "biped/core/error.h"
#include "biped/io/csv.h"

namespace biped {

const std::vector<std::string>& trajectoryColumns() {
  static const std::vector<std::string> cols = {"time",   "theta1", "theta2", "omega1",
                                                "omega2", "tau1",   "tau2",   "trunk_mass"};
  return cols;
}

void Trajectory::writeCsv(const std::string& path) const {
  io::CsvFileWriter w(path, trajectoryColumns());
  for (const auto& s : samples)
    w.addRow({s.t, s.x[0], s.x[1], s.x[2], s.x[3], s.tau[0], s.tau[1], s.trunk_mass});
  w.commit();
}

std::vector<double> Trajectory::column(int which) const {
  std::vector<double> out;
  out.reserve(samples.size());
  for (const auto& s : samples) {
    if (which == 0) out.push_back(s.t);
    else if (which <= 4) out.push_back(s.x[which - 1]);
    else if (which <= 6) out.push_back(s.tau[which - 5]);
    else out.push_back(s.trunk_mass);
  }
  return out;
}

Trajectory rollout(Plant& plant, Controller& controller, const State4& x0, double duration,
                   double dt) {
  EpisodeSpec spec;
  spec.model = plant.model();
  spec.dt_s = dt;
  spec.carried = spec.told = plant.schedule();
  spec.bounds = {INFINITY, INFINITY};  // a rollout runs its whole duration
  Episode ep(plant, spec);
  EpisodeRun run = runEpisode(ep, controller, x0, duration);
  if (run.failure == Failure::kSimulation) throw SimulationError(run.message);
  return std::move(run.trajectory);
}

}  // namespace biped
