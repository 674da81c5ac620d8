#pragma once
// The step-size control both of our Runge–Kutta pairs use (verner7.h, dormand_prince.h):
// a control step of `dt` in n equal substeps, n chosen by the pair's error estimate.
#include <algorithm>
#include <cmath>

namespace biped::rk {

// A substep's error norm, Hairer's RMS of err_i / (tol (1 + max(|y_i|, |y1_i|))): the
// substep passes when it is at most 1.
template <int N>
double errorNorm(const double* y, const double* y1, const double* err, double tol) {
  double sum = 0;
  for (int i = 0; i < N; ++i) {
    const double sc = tol * (1.0 + std::max(std::fabs(y[i]), std::fabs(y1[i])));
    sum += (err[i] / sc) * (err[i] / sc);
  }
  return std::sqrt(sum / N);
}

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
      const double r = errorNorm<N>(ys, next, err, tol);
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

// Integrates y (N values) over `dt` in substeps of the stepper S whose sizes follow the
// error estimate (the textbook controller: h × 0.9 r^(-1/(p+1)), within ×0.2 .. ×4), the
// last one cut to land exactly on dt. For a model whose stiff spot is local (a Coulomb
// crossing: a few milliseconds of the 20 ms step), where integrate() would halve the
// whole step for it. The first substep is dt / max(`n`, min_n); `n` is left at the
// number of substeps of the size the controller proposed last, for the next call.
// Returns false if more than max_n substeps (rejected ones included) would be taken (y
// is then left unchanged). S as for integrate(); S::kOrder is the order of its estimate.
template <int N, class S>
bool integrateAdaptive(S& stepper, double* y, double dt, double tol, int* n, int min_n,
                       int max_n, long* evaluations) {
  double ys[N], next[N], err[N];
  for (int i = 0; i < N; ++i) ys[i] = y[i];
  *evaluations += stepper.start(ys);
  if (*n < min_n) *n = min_n;
  double h = dt / *n, t = 0;
  for (int taken = 0; t < dt;) {
    if (++taken > max_n) return false;
    const double left = dt - t;
    const bool last = h >= left * (1 - 1e-9);
    const double hs = last ? left : h;
    stepper.restart();
    *evaluations += stepper.step(ys, hs, next, err);
    const double r = errorNorm<N>(ys, next, err, tol);
    if (!(r == r)) return false;  // NaN: the state is lost
    const double factor = r > 0 ? 0.9 * std::pow(r, -1.0 / (S::kOrder + 1)) : 4.0;
    if (r <= 1.0) {
      for (int i = 0; i < N; ++i) ys[i] = next[i];
      t = last ? dt : t + hs;
      h = hs * std::min(4.0, std::max(0.2, factor));
    } else {
      h = hs * std::max(0.2, std::min(0.9, factor));
    }
  }
  for (int i = 0; i < N; ++i) y[i] = ys[i];
  const double m = std::ceil(dt / h - 1e-9);
  *n = m < min_n ? min_n : m > max_n ? max_n : static_cast<int>(m);
  return true;
}

}  // namespace biped::rk
