#pragma once
// Output error by multiple shooting through the closed-form twin: the log is cut into
// short segments; each segment's initial state (θ1, θ2, ω1, ω2) is a free parameter,
// and the model, driven by the logged torques (held, or interpolated for sample
// timing), is integrated from it with fixed-step RK4 (so the residuals are smooth in
// the parameters) to predict every measured angle (and rate, where the log has them).
// Residuals are the measurement errors scaled by each column's noise level, through a
// Huber-like square-root transform per residual; Ceres differentiates the templated
// RK4 with autodiff. The data are never differentiated, so noise stays in the outputs,
// where least squares expects it.
//
// Segments must be short where the plant is unstable (the biped's fastest pole is
// about 42 1/s: an error grows e^(42 L) over a segment of L seconds).
#include <functional>

#include "biped/identify/equation_error.h"
#include "biped/identify/validation.h"

namespace biped::identify {

struct OutputErrorOptions {
  double segment_s = 0.1;        // segment length L, s
  double max_substep_s = 0.0025; // RK4 step at most this, s
  double huber = 3.0;            // in noise standard deviations
  // Continuity between consecutive segments: the defect between a segment's end state
  // and the next segment's initial state is a residual, scaled by these (the process
  // noise the model is allowed per segment). 0: independent segments.
  double continuity_angle = 1e-4;  // rad
  double continuity_rate = 1e-3;   // rad/s
  int max_iterations = 100;
  int reweight_passes = 1;       // re-solves with noise levels from the residuals
  // Covariance: the sandwich over segment clusters (uncertainty.h; neighbours within
  // 0.2 s correlated) or, false, the white-residual σ²·(JᵀJ)⁻¹ (`--oe-covariance plain`).
  bool sandwich = true;
  bool uncertainty = true;       // false: no covariance (a short exploratory solve)
  bool verbose = false;
  // Hold the model parameters at `initial` and fit only the segment states (a model
  // check: validation of a fit made by another method).
  bool fix_parameters = false;
  // Called after every Ceres iteration (iteration, cost); e.g. progress on a terminal.
  std::function<void(int, double)> progress;
};

FitResult fitOutputError(const BipedModel& model, const ParameterSet& ps,
                         const std::vector<PreparedLog>& logs, const std::vector<double>& initial,
                         const OutputErrorOptions& options = {});

// Measured minus simulated motion at every row of every log (scaled by each channel's
// noise level; NaN at outlier rows), from the segment states and noise levels of
// `fit` (an output-error fit of these logs with these options), and the logged torques
// as inputs: the series validation.h tests.
std::vector<ResidualSeries> simulationResiduals(const BipedModel& model, const ParameterSet& ps,
                                                const std::vector<PreparedLog>& logs, const FitResult& fit,
                                                const OutputErrorOptions& options = {});

// Measured and predicted angles of one log along its segments (for plots), with the
// segment state from the smoothed log (or `segment_states`), the given model and the
// log's torque (or `signals`, e.g. a fit's with its unseen commands); NaN between segments.
struct AnglePrediction {
  std::vector<double> t, measured[2], predicted[2];
};
AnglePrediction predictAngles(const BipedModel& model, const PreparedLog& log,
                              const OutputErrorOptions& options = {},
                              const std::vector<std::vector<double>>* segment_states = nullptr,
                              const std::vector<TorqueSignal>* signals = nullptr);

}  // namespace biped::identify
