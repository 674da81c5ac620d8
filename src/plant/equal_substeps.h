#pragma once
// The step-size control both of our Runge–Kutta pairs use (verner7.h, dormand_prince.h):
// a control step of `dt` in n equal substeps, n chosen by the pair's error estimate.
#include <algorithm>
#include <cmath>

namespace biped::rk {

// Integrates y (N values) over `dt` in n equal substeps of the stepper S, choosing n:
// it starts from max(`n`, min_n) (`n` is the caller's memory), doubles it and starts
// over while any substep's error norm exceeds 1 (Hairer's RMS of e_i / (tol (1 + |y_i|))),
// and afterwards lowers it (not below min_n) for the next call when half as many
// substeps would have passed (the error of one substep scales as h^(p+1): halving n
// multiplies it by S::kHalving = 2^(p+1); a margin of 2 is kept). Equal substeps land
// exactly on dt. Returns false if n would exceed max_n (y is then left unchanged).
// S provides: int start(const double* y0) (evaluations spent once per call),
// void restart() (before each try of n), int step(const double* y, double h,
// double* y1, double* err) (one substep; returns its evaluations).
template <int N, class S>
bool integrate(S& stepper, double* y, double dt, double tol, int* n, int min_n, int max_n,
               long* evaluations) {
  double y0[N], ys[N], err[N];
  for (int i = 0; i < N; ++i) y0[i] = y[i];
  *evaluations += stepper.start(y0);
  if (*n < min_n) *n = min_n;
  for (;;) {
    const int steps = *n;
    const double h = dt / steps;
    double worst = 0;  // largest error / tolerance over the substeps
    for (int i = 0; i < N; ++i) ys[i] = y0[i];
    stepper.restart();
    bool ok = true;
    for (int s = 0; s < steps && ok; ++s) {
      double next[N];
      *evaluations += stepper.step(ys, h, next, err);
      double sum = 0;
      for (int i = 0; i < N; ++i) {
        const double sc = tol * (1.0 + std::max(std::fabs(ys[i]), std::fabs(next[i])));
        sum += (err[i] / sc) * (err[i] / sc);
      }
      const double r = std::sqrt(sum / N);
      if (!(r <= worst)) worst = r;  // NaN propagates as a failure
      if (!(worst <= 1.0)) ok = false;
      for (int i = 0; i < N; ++i) ys[i] = next[i];
    }
    if (ok) {
      for (int i = 0; i < N; ++i) y[i] = ys[i];
      if (steps / 2 >= min_n && worst * S::kHalving < 0.5) *n = steps / 2;
      return true;
    }
    if (steps * 2 > max_n) return false;
    *n = steps * 2;
  }
}

}  // namespace biped::rk
