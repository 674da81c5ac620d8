#include "biped/control/trajectory.h"

#include <cmath>

#include "biped/control/controller.h"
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
  Trajectory traj;
  plant.reset(0.0, x0);
  controller.reset();
  const long steps = std::lround(duration / dt);
  traj.samples.reserve(static_cast<size_t>(steps) + 1);
  for (long k = 0; k < steps; ++k) {
    Sample s;
    s.t = plant.time();
    s.x = plant.state();
    s.trunk_mass = plant.schedule().massAt(s.t, s.x[0], s.x[1]);
    Observation obs{s.t, s.x, s.trunk_mass};
    s.tau = plant.step(controller.act(obs), dt);
    traj.samples.push_back(s);
  }
  Sample last;
  last.t = plant.time();
  last.x = plant.state();
  last.trunk_mass = plant.schedule().massAt(last.t, last.x[0], last.x[1]);  // as every row
  traj.samples.push_back(last);
  return traj;
}

}  // namespace biped
