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

#include "plant/equal_substeps.h"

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

// The substep of rk::integrate.
template <int N, class F>
struct Stepper {
  F& f;
  double k0[N], k1[N];  // f at the start of the control step, and of the next substep
  static constexpr double kHalving = 32.0;
  int start(const double* y0) {
    f(y0, k0);  // the same for every try of n
    return 1;
  }
  void restart() {
    for (int i = 0; i < N; ++i) k1[i] = k0[i];
  }
  int step(const double* ys, double h, double* next, double* err) {
    double k7[N];
    dormand_prince::step<N>(f, ys, k1, h, next, k7, err);
    for (int i = 0; i < N; ++i) k1[i] = k7[i];
    return 6;
  }
};

// Integrates y over `dt` in n equal substeps of step(), n chosen by its error estimate
// (rk::integrate, equal_substeps.h; error ~ h^5), with the 7th evaluation of each
// substep reused as the next one's first. Returns false if n would exceed max_n (y is
// then left unchanged).
template <int N, class F>
bool integrate(F&& f, double* y, double dt, double tol, int* n, int min_n, int max_n,
               long* evaluations) {
  Stepper<N, F> stepper{f, {}, {}};
  return rk::integrate<N>(stepper, y, dt, tol, n, min_n, max_n, evaluations);
}

}  // namespace biped::dormand_prince
