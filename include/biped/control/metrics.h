#pragma once
// Run metrics shared by evaluate, scenarios and the paper reproduction, so every
// table measures the same thing.
#include "biped/control/trajectory.h"

namespace biped {

// The paper's failure bounds: |θ1| > 0.209 rad or |θ2| > 0.1046 rad.
struct FailureBounds {
  double theta1 = 0.209;   // rad
  double theta2 = 0.1046;  // rad
  bool violated(const State4& x) const;
};

// Residual limit-cycle amplitude of angle `which` (0: θ1, 1: θ2): half the
// peak-to-peak range over the last `tail_fraction` of the run, rad.
double limitCycleAmplitude(const Trajectory& t, int which, double tail_fraction = 0.5);

// Index of the first sample outside the bounds, or -1 if the run stayed inside.
long firstFailure(const Trajectory& t, const FailureBounds& b);

}  // namespace biped
