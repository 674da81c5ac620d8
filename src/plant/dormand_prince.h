#pragma once
// One step of the Dormand–Prince 5(4) pair (J. R. Dormand, P. J. Prince 1980, "RK5(4)7M",
// MATLAB's ode45): order 5 from 6 derivative evaluations, a 4th-order error estimate
// from a 7th at the new point, which is also the next step's first (FSAL) while the
// torque is held. At the 20 ms control period one step usually meets the tolerance: 7
// evaluations per control step against Verner 7(6)'s 10, for a larger local error
// (BENCHMARKS.md measures both against the 1e-12 reference).
// tests/plant/dormand_prince_test.cc measures the order.
#include <algorithm>
#include <cmath>

namespace biped::dormand_prince {

// c_i, a_ij, and b_j − b̂_j for the estimate (b_j is the last row of a: FSAL).
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                 a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                 a64 = 49.0 / 176, a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                 b6 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                 e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;

// Advances y (N values) by h with f(const double* y, double* dydt) (time-independent:
// the torque is held over the step), from k1 = f(y). Writes the new state to y1, its
// derivative f(y1) to k7 (the next step's k1), and the estimate of each component's
// local error to err.
template <int N, class F>
void step(F&& f, const double* y, const double* k1, double h, double* y1, double* k7,
          double* err) {
  double k2[N], k3[N], k4[N], k5[N], k6[N], t[N];
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * a21 * k1[i];
  f(t, k2);
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
  f(t, k3);
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
  f(t, k4);
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
  f(t, k5);
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
  f(t, k6);
  for (int i = 0; i < N; ++i)
    y1[i] = y[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
  f(y1, k7);
  for (int i = 0; i < N; ++i)
    err[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
}

// Integrates y over `dt` in n equal steps, as verner7::integrate does (the same RMS
// error norm, doubling n and starting over while a step fails, lowering it for the next
// call when half as many would have passed; error ~ h^5 here), with the 7th evaluation
// of each step reused as the next step's first. Returns false if n would exceed max_n
// (y is then left unchanged).
template <int N, class F>
bool integrate(F&& f, double* y, double dt, double tol, int* n, int min_n, int max_n,
               long* evaluations) {
  double k1[N], y0[N], ys[N], err[N], k0[N];
  for (int i = 0; i < N; ++i) y0[i] = y[i];
  f(y0, k0);  // f at the start: the same for every try of n
  ++*evaluations;
  if (*n < min_n) *n = min_n;
  for (;;) {
    const int steps = *n;
    const double h = dt / steps;
    double worst = 0;  // largest error / tolerance over the steps
    for (int i = 0; i < N; ++i) ys[i] = y0[i];
    for (int i = 0; i < N; ++i) k1[i] = k0[i];
    bool ok = true;
    for (int s = 0; s < steps && ok; ++s) {
      double next[N], k7[N];
      step<N>(f, ys, k1, h, next, k7, err);
      *evaluations += 6;
      // Hairer's RMS norm: sc_i = tol (1 + max(|y_i|, |y1_i|)), absolute and relative.
      double sum = 0;
      for (int i = 0; i < N; ++i) {
        const double sc = tol * (1.0 + std::max(std::fabs(ys[i]), std::fabs(next[i])));
        sum += (err[i] / sc) * (err[i] / sc);
      }
      const double r = std::sqrt(sum / N);
      if (!(r <= worst)) worst = r;  // NaN propagates as a failure
      if (!(worst <= 1.0)) ok = false;
      for (int i = 0; i < N; ++i) ys[i] = next[i];
      for (int i = 0; i < N; ++i) k1[i] = k7[i];
    }
    if (ok) {
      for (int i = 0; i < N; ++i) y[i] = ys[i];
      // Error scales as h^5: half the steps multiply it by 2^5 = 32; keep a margin.
      if (steps / 2 >= min_n && worst * 32.0 < 0.5) *n = steps / 2;
      return true;
    }
    if (steps * 2 > max_n) return false;
    *n = steps * 2;
  }
}

}  // namespace biped::dormand_prince
