#pragma once
// Equation error: at every sample, the inverse dynamics of the model (motorTorques in
// plant/biped_dynamics.h, differentiated by Ceres autodiff) on the smoothed angles,
// rates and accelerations must reproduce the kernel-filtered measured torques. One
// residual block per sample (ankle and, where its torque is known, knee), each
// equation scaled by its own robust residual scale, Huber loss, lower bounds.
//
// Cheap (milliseconds) and needs no initial guess, but the regressors are
// differentiated noisy data: with weak excitation the damping comes out biased.
#include <string>
#include <vector>

#include "biped/identify/fit_parameters.h"
#include "biped/identify/prepared_log.h"
#include "biped/identify/uncertainty.h"
#include "biped/model/biped_model.h"

namespace biped::identify {

struct FitOptions {
  double huber = 2.5;      // robust loss width, in residual standard deviations
  int max_iterations = 100;
  bool verbose = false;    // Ceres progress to stdout
  // Each log's torque columns may carry their own constant offset per joint (a torque
  // sensor whose zero changes between runs): the fit leaves each log's mean residual
  // of each equation out, so no offset biases the model's terms. The offsets are not
  // part of the model (a new log has its own).
  bool log_offsets = false;
  // Both equations weighted alike, by their pooled residual spread (N m for N m, as the
  // scorers pool them), instead of each by its own.
  bool pooled_weights = false;
};

// One method's result.
struct FitResult {
  std::string method;             // "equation" or "output"
  std::vector<double> values;     // fitted values, in ParameterSet order
  Uncertainty uncertainty;
  bool converged = false;
  std::string summary;            // Ceres FullReport (every stage)
  size_t samples = 0;             // rows that entered the fit
  size_t residuals = 0;
  double rms_residual = 0.0;      // in `rms_units`
  std::string rms_units;
  double seconds = 0.0;           // wall time of the solves
  double cost = 0.0;              // Ceres' final cost (½ Σ r²)
  // Output error: ½ Σ ((measured − simulated)/σ₀)² over every channel and row, σ₀ the
  // differentiator's noise levels (not re-weighted): the same weights for every start,
  // so fits from different starts compare by it (`cost` is after each one's own
  // re-weighting, about half the residual count whatever the fit).
  double common_cost = 0.0;
  // Output error: the fitted initial state of every segment, logs in order.
  std::vector<std::vector<double>> segment_states;
  // Output error: per log, the noise level of each channel (θ1, θ2[, ω1, ω2]) used.
  std::vector<std::vector<double>> noise;
  // Output error on held_sampled logs: the commands no row saw, fitted as nuisance
  // parameters, and per log both joints' torque signals with them in place.
  size_t free_commands = 0;
  std::vector<std::vector<TorqueSignal>> signals;
  // Output error stopped at its iteration cap (not converged): how far each parameter
  // (ParameterSet order) and the cost moved over its last `creep_iterations` iterations,
  // so the caller can say whether the values were still moving by a visible amount.
  int creep_iterations = 0;
  std::vector<double> creep_values;
  double creep_cost = 0.0;
};

FitResult fitEquationError(const BipedModel& model, const ParameterSet& ps,
                           const std::vector<PreparedLog>& logs, const std::vector<double>& initial,
                           const FitOptions& options = {});

// Torques the model predicts from the smoothed motion of a log (inverse dynamics), N m,
// and the kernel-filtered measured ones, at rows with a complete window.
struct TorquePrediction {
  std::vector<double> t, measured[2], predicted[2];
};
TorquePrediction predictTorques(const BipedModel& model, const PreparedLog& log);

// RMS of (measured − predicted) per joint, over the rows of predictTorques; a joint
// whose torque is unknown gets NaN. `raw` compares with the unfiltered torque column.
struct TorqueRmse {
  double joint[2] = {0, 0};
  size_t samples = 0;
};
TorqueRmse torqueRmse(const BipedModel& model, const std::vector<PreparedLog>& logs, bool raw = false);

}  // namespace biped::identify
