#pragma once
// The torque a joint applied over time, rebuilt from a log's torque column by the
// column's timing convention (docs/formats.md, motion logs; docs/identify.md):
//  - zoh: the row's torque holds from the row until the next row (a command held by a
//    controller that runs at the logger's rows; what `biped record` writes by default);
//  - sample: an instantaneous measurement at the row, linearly interpolated (a motor's
//    measured current);
//  - held_sampled: a command held by a controller running at its own rate, read by a
//    logger at its own instants: each row holds the command in force at that instant.
//    The command switches at the controller's instants t = φ + k/rate, not at rows;
//    the phase φ is found from the rows where the column changes (a switch lies in
//    (t_i, t_i+1] exactly where it does), and a command no row saw starts at the mean
//    of the seen commands around it (the half-width by leave-one-out on the seen ones).
// A signal can be read shifted by an actuation delay d (the torque acting at t is the
// signal at t − d), with the derivative in d, for fitting the delay.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace biped::identify {

struct TorqueSignal {
  bool linear = false;         // piecewise linear between knots (else held from each knot)
  std::vector<double> knot;    // s, strictly increasing
  std::vector<double> value;   // N m at (linear) or from (held) each knot
  // held_sampled: 1 where no row saw the command (its value is interpolated; output
  // error fits it as a nuisance parameter). Empty: every value was seen.
  std::vector<uint8_t> unseen;
  double unseen_sigma = 0.0;   // N m, the prior's width: leave-one-out spread of the seen commands
                               // about the mean of their seen neighbours within ±unseen_window
  int unseen_window = 1;       // instants each side averaged for an unseen command's prior mean

  // The signal at time t (before the first knot: the first value; after the last: the last).
  double at(double t) const;
  // Index of the last knot at or before t (0 before the first).
  size_t segment(double t) const;
};

// The phase and rate found for a held_sampled column.
struct HeldCommandClock {
  double period_s = 0.0;     // 1 / controller rate
  double phase_s = 0.0;      // the controller's instants are phase + k · period
  size_t switches_unexplained = 0;  // rows where the column changed without an instant between
};

// zoh (held from each row) or sample (linear between rows).
TorqueSignal rowSignal(const std::vector<double>& t, const std::vector<double>& tau, bool linear);

// held_sampled: the controller's clock from the rows where any of the `columns` changes,
// then each column's command per controller instant. `rate_hz` > 0.
HeldCommandClock findHeldCommandClock(const std::vector<double>& t,
                                      const std::vector<const std::vector<double>*>& columns,
                                      double rate_hz);
TorqueSignal heldSampledSignal(const std::vector<double>& t, const std::vector<double>& tau,
                               const HeldCommandClock& clock);

// ∫ K(s) τ(t0 + s − d) ds for a kernel K given on consecutive pieces [a_k, a_k+1] of local
// time s, linear from Ka[k] to Kb[k] on each; `d_value` and `d_derivative` (in d) out.
struct KernelPieces {
  std::vector<double> a;       // size n + 1: piece boundaries, local time (s)
  std::vector<double> ka, kb;  // size n: kernel at the left and right end of each piece
};
void kernelIntegral(const KernelPieces& K, const TorqueSignal& sig, double t0, double d, double* value,
                    double* derivative);

}  // namespace biped::identify
