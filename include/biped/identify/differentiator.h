#pragma once
// The zero-phase smoothing differentiator: a local polynomial fit (Savitzky–Golay
// generalized to uneven time steps). For every sample i, a polynomial of degree d in
// (t − t_i) is fitted by least squares to the samples with |t_j − t_i| ≤ H; its value
// and first two derivatives at t_i are the estimates. The window is centred in time, so
// the estimate has no phase lag; the fit reproduces polynomials up to degree d exactly.
//
// Each estimate is a linear combination Σ w_j x_j of the samples. The acceleration
// estimate therefore equals ∫ K(s) α(s) ds for a kernel K (piecewise linear for
// α̂ from angles, piecewise constant for α̂ from rates) that integrates to 1. Torques
// are passed through the same kernel, ∫ K(s) τ(s) ds, exactly for the torque signal of
// the log's timing convention (torque_signal.h), so that the equation M α̂ + h ≈ τ̃
// compares like with like even when the torque jumps every row or between rows.
//
// Outliers: samples whose standardized residual against the fit exceeds a threshold
// (robust scale from the median absolute deviation) get zero weight, and the fit is
// repeated. The same residuals give each column's noise level.
#include <cstdint>
#include <string>
#include <vector>

#include "biped/identify/motion_log.h"
#include "biped/identify/torque_signal.h"

namespace biped::identify {

// Where the log has velocity columns: kAuto takes α̂ and ω̂ from whichever (angles or
// rates) gives the smaller noise for the estimated noise levels; kAngles ignores the
// velocity columns; kRates always uses them.
enum class RateUse { kAuto, kAngles, kRates };

struct DifferentiatorOptions {
  double half_window_s = 0.05;  // H, s (the window is 2H wide)
  int degree = 4;               // of the local polynomial (≥ 2)
  double outlier_z = 6.0;       // robust z-score above which a sample is an outlier; 0: off
  int outlier_passes = 3;
  RateUse use_rates = RateUse::kAuto;
  // Equation error low-passes both sides of the equation with a local polynomial
  // smoother of this half window (s) and degree, so fast terms the differentiator window
  // cannot follow (gravity and Coriolis on fast swings, friction switching) are filtered
  // exactly as the torque is. 0: compare sample by sample.
  double filter_s = 0.1;
  int filter_degree = 2;
};

// Estimates for one log, at every row.
struct SmoothedLog {
  std::vector<double> theta[2], omega[2], alpha[2];  // rad, rad/s, rad/s^2
  std::vector<double> omega_from_angles[2];           // rad/s, always from the angles (for checks)
  // The acceleration estimate's kernel at every row (local time from the row): the
  // torque through it, ∫ K(s) τ(t_i + s) ds, is what M α̂ + h must match.
  std::vector<KernelPieces> kernel;
  std::vector<uint8_t> complete;  // 1 where the window reaches H on both sides
  std::vector<uint8_t> outlier;   // 1 where any measured column of the row was rejected
  double angle_noise[2] = {0, 0}; // σ of the measured angle columns, rad
  double rate_noise[2] = {0, 0};  // σ of the measured rate columns, rad/s (0: none)
  bool rates_used = false;        // α̂, ω̂ came from the velocity columns
  size_t outliers = 0;
};

// Throws InputError naming the log if the time steps are too coarse for the window.
SmoothedLog smoothLog(const MotionLog& log, const DifferentiatorOptions& options = {});

// The local polynomial estimator at one sample (exposed for tests): weights w such that
// Σ_j w[k][j − lo] x_j is the k-th derivative at t_i (k = 0, 1, 2), over rows lo..hi.
struct LocalWeights {
  size_t lo = 0, hi = 0;  // inclusive row range
  std::vector<double> w[3];
};
LocalWeights localPolynomialWeights(const std::vector<double>& t, size_t i, double half_window_s,
                                    int degree, const std::vector<uint8_t>* rejected = nullptr);

// The kernel K of the estimator α̂ = Σ w_j x_j at row i, where x is an angle (order 2:
// K piecewise linear) or a rate (order 1: piecewise constant), on the row intervals of
// the window.
KernelPieces kernelPieces(const std::vector<double>& t, size_t i, const LocalWeights& lw, int order);

// ∫ K(s) τ(s) ds for that kernel, τ held from each row (kZoh) or interpolated (kSample).
double kernelTorque(const std::vector<double>& t, const std::vector<double>& tau, TorqueTiming timing,
                    size_t i, const LocalWeights& lw, int order);

}  // namespace biped::identify
