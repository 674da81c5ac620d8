#pragma once
// Model validation by residual analysis, as in Ljung's `resid` (System Identification,
// 2nd ed., §16.6): with the fitted model, the measured motion is simulated from fitted
// segment states (output_error.h) and the residuals e = measured − simulated, per
// channel scaled by its noise level, are tested
//  - for whiteness: the autocorrelation r_e(k), k = 1..M, against the band ±z/√N, and
//    the portmanteau statistic N Σ r_e(k)² against χ²(M);
//  - for independence of past inputs: the cross-correlation r_eu(k) = corr(e(t),
//    u(t − k)) with each logged torque, with the joint statistic N R̂ᵀ (λ R_u)⁻¹ R̂
//    against χ²(M) for k = 1..M (the input leading the residual). A model that fits
//    leaves nothing of the past input in the residual; an unmodelled delay does.
//    Lags k ≤ 0 (the input at or after the residual) are shown but not tested: in a
//    closed loop the controller reacts to the measurement noise, so they correlate by
//    design.
// Each test passes at a family-wise level of 1 % over all tests of a run (Bonferroni).
#include <string>
#include <vector>

namespace biped::identify {

struct CrossTest {
  std::string input;              // "tau1" or "tau2"
  std::vector<double> r;          // r_eu(k), k = −max_lag..max_lag (index k + max_lag)
  double statistic = 0.0, limit = 0.0;
  int worst_lag = 0;              // the tested lag (≥ 1) with the largest |r_eu|
  bool passed = true;
};

struct ResidualTest {
  std::string log;                // the log's source
  std::string channel;            // theta1, theta2, omega1, omega2
  size_t samples = 0;             // N
  std::vector<double> r;          // r_e(k), k = 0..max_lag
  double band = 0.0;              // per-lag band ±z/√N (99 %)
  double statistic = 0.0, limit = 0.0;
  int worst_lag = 0;
  bool passed = true;             // the whiteness test
  std::vector<CrossTest> cross;
};

struct Validation {
  bool done = false;              // false: no residuals were tested
  int max_lag = 0;                // M, rows
  double level = 0.01;            // family-wise
  bool passed = true;
  std::vector<ResidualTest> tests;
  std::vector<std::string> findings;  // what failed, in words
};

// One log's residual series for validation: per channel, e (scaled), with NaN where a
// row has no residual (outliers, not simulated); inputs per row.
struct ResidualSeries {
  std::string log;
  std::vector<std::string> channels;
  std::vector<std::vector<double>> e;       // [channel][row]
  std::vector<std::string> inputs;
  std::vector<std::vector<double>> u;       // [input][row]
};

// Runs the tests on the series; max_lag ≤ 0 picks M = min(25, N / 20).
Validation validateResiduals(const std::vector<ResidualSeries>& series, int max_lag = 0);

// The χ²(k) quantile at probability p (Wilson–Hilferty), and the standard normal one.
double chiSquareQuantile(double p, int k);
double normalQuantile(double p);

}  // namespace biped::identify
