#pragma once
// Scoring a model on a log by how well it predicts the log's measured torques, under
// two scorers, so that a claim can be checked under more than one:
//  - "biped", the project's: inverse dynamics on the motion smoothed by the project's
//    differentiator at its default settings (±0.05 s quartic, residual filter ±0.1 s),
//    against the torque through the same kernel (differentiator.h); fixed settings, so
//    every model and every fit is scored alike, whatever settings it was fitted with;
//  - "dfki", the way the DFKI double-pendulum identification scripts score: angles
//    low-passed by a 2nd-order Butterworth (8 Hz) run forward and backward (zero phase,
//    odd padding and steady-state start as scipy's filtfilt), rates and accelerations by
//    central differences on the actual time stamps (numpy.gradient's rule) applied
//    twice, the measured torque through the same filter, 0.2 s trimmed at both ends.
// Both give the RMSE per joint and pooled over both joints' samples,
// √((Σe1² + Σe2²)/2N). A model's actuation delay d is honoured: it is compared with the
// torque measured d earlier.
#include <string>
#include <utility>
#include <vector>

#include "biped/identify/prepared_log.h"

namespace biped::identify {

struct TorqueScore {
  double rmse[2] = {0, 0};  // N m per joint (NaN where the joint's torque is unknown)
  double pooled = 0.0;      // N m, both joints' samples
  size_t samples = 0;       // rows scored
};

struct DfkiScoreOptions {
  double cutoff_hz = 8.0;   // Butterworth cut-off
  double trim_s = 0.2;      // dropped at both ends
};

// The DFKI preprocessing of a log (the project's conventions, docs/formats.md): filtered angles, their rates and
// accelerations, the filtered measured torques, and which rows survive the trim.
struct DfkiSignals {
  std::vector<double> theta[2], omega[2], alpha[2], tau[2];
  std::vector<uint8_t> scored;
};
DfkiSignals dfkiSignals(const MotionLog& log, const DfkiScoreOptions& o = {});

// The DFKI-style score of `model` on `log` (already in the project's conventions).
TorqueScore dfkiScore(const BipedModel& model, const MotionLog& log, const DfkiScoreOptions& o = {});
// The project's score on a log prepared with the default DifferentiatorOptions.
TorqueScore bipedScore(const BipedModel& model, const PreparedLog& log);
// Pools scores of several logs (by their samples).
TorqueScore pooled(const std::vector<TorqueScore>& scores);

// Zero-phase 2nd-order Butterworth low-pass of x sampled at fs (exposed for tests).
std::vector<double> butterworthFiltfilt(const std::vector<double>& x, double cutoff_hz, double fs_hz);
// numpy.gradient on uneven time stamps: second-order central differences inside,
// first-order at the ends.
std::vector<double> gradient(const std::vector<double>& f, const std::vector<double>& t);

// A model's held-out scores on logs under both scorers.
struct HoldoutScore {
  std::string model;
  TorqueScore biped, dfki;
};
std::vector<HoldoutScore> scoreModels(const std::vector<std::pair<std::string, BipedModel>>& models,
                                      const std::vector<MotionLog>& logs);

}  // namespace biped::identify
