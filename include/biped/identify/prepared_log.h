#pragma once
// A log ready for fitting: the measurements, their smoothed derivatives and kernel-
// filtered torques (differentiator.h), and the trunk mass of every row (the log's
// column, or the model's phase schedule at the measured posture).
#include <vector>

#include "biped/identify/differentiator.h"
#include "biped/identify/motion_log.h"
#include "biped/model/biped_model.h"

namespace biped::identify {

struct PreparedLog {
  MotionLog log;
  SmoothedLog smooth;
  // Each joint's torque over time by the log's timing convention (torque_signal.h).
  TorqueSignal torque[2];
  HeldCommandClock clock;          // held_sampled: the controller clock found in the log
  // The torque through each row's acceleration kernel, ∫ K(s) τ(t_i + s − d) ds, for
  // the joints' delays d = kernel_delay (the model's when prepared), N m.
  std::vector<double> tau[2];
  double kernel_delay[2] = {0, 0};
  std::vector<double> trunk_mass;  // kg, per row
  double smooth_window_s = 0.0;    // the differentiator's half window H, s
  double filter_s = 0.0;           // the residual filter's half window, s
  // Rows whose derivative window is complete and that are no outliers.
  std::vector<uint8_t> usable;
  // Equation error compares both sides of the equation low-passed by the same zero-phase
  // filter: at each output row, Σ_j w_j (τ̃_j − τ_model,j) over usable rows j.
  struct Output {
    size_t row;
    std::vector<std::pair<size_t, double>> weights;
  };
  std::vector<Output> outputs;
};

// Smooths `log` and checks its velocity columns against the derivative of its angles
// (a factor 57 means degrees read as radians; a negative factor, a flipped sign): an
// InputError names the file, the header line and the column.
PreparedLog prepareLog(MotionLog log, const BipedModel& model, const DifferentiatorOptions& d);

// The kernel-filtered torque of `joint` at every row for delay `delay` (s), and its
// derivative in the delay where `derivative` is given (rows without a complete window: 0).
void kernelTorques(const PreparedLog& L, int joint, double delay, std::vector<double>& value,
                   std::vector<double>* derivative = nullptr);

}  // namespace biped::identify
