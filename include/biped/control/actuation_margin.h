#pragma once
// How much actuation delay and lag a linear state feedback tolerates: the spectral
// radius of the closed loop's one-control-step map on the plant linearized at upright,
// with the command held over the step, delayed by `delay` (any length, fractions of a
// step exact) and passed through a first-order lag. Radius >= 1: the loop diverges
// even in the linear region (torque limits only make it worse). Training under
// randomized delay and lag uses it to say which draws no linear controller of the
// model's LQR design could balance (a table learning from such episodes learns only
// failure).
#include <Eigen/Core>

#include "biped/plant/actuator.h"
#include "biped/plant/linearize.h"

namespace biped {

// Spectral radius of x_{k+1} = f(x_k, ...) under u_k = −K x_k through `act`.
// Throws InputError on a negative delay or lag (ActuationParams::validate).
double closedLoopRadius(const LinearModel& lin, const Eigen::Matrix<double, 2, 4>& K, double dt_s,
                        const ActuationParams& act);

// The linear lag margin of the same loop: the smallest first-order lag (s) of the ankle
// command, behind `delay` s of dead time, at which closedLoopRadius reaches 1 (found by a
// scan in 0.5 ms steps, then bisection to 1e-7 s). 0 when the loop is unstable without
// lag; `max_lag` when it is still stable there.
double lagMargin(const LinearModel& lin, const Eigen::Matrix<double, 2, 4>& K, double dt_s,
                 double delay_s = 0.0, double max_lag_s = 0.1);

// The linear delay margin of the same loop without lag: the smallest dead time (s) of
// the ankle command at which closedLoopRadius reaches 1 (the same scan and bisection).
double delayMargin(const LinearModel& lin, const Eigen::Matrix<double, 2, 4>& K, double dt_s,
                   double max_delay_s = 0.1);

}  // namespace biped
