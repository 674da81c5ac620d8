#pragma once
// A recorded run: one sample per control step, in the motion-log columns
// time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass (docs/formats.md). A row's torque is the one
// applied from that row's time until the next row's (zero-order hold).
#include <string>
#include <vector>

#include "biped/plant/plant.h"

namespace biped {

struct Sample {
  double t = 0.0;
  State4 x = State4::Zero();
  Torque2 tau = Torque2::Zero();
  double trunk_mass = 0.0;
};

struct Trajectory {
  std::vector<Sample> samples;
  // Header row first, no comment lines (metadata belongs in a JSON file beside it).
  void writeCsv(const std::string& path) const;
  std::vector<double> column(int which) const;  // 0 t, 1..4 x, 5..6 tau, 7 mass
};

const std::vector<std::string>& trajectoryColumns();

// Runs `controller` on `plant` from x0 at t = 0 for `duration_s` with control period
// dt, without failure bounds or disturbances (an Episode, control/episode.h); the last
// row holds the final state (torque 0). A SimulationError propagates.
Trajectory rollout(Plant& plant, class Controller& controller, const State4& x0, double duration_s,
                   double dt_s);

}  // namespace biped
