#pragma once
// One step of Verner's "most efficient" 7(6) Runge–Kutta pair (J. H. Verner, 2010):
// order 7 from 9 derivative evaluations, a 6th-order error estimate from a 10th.
// Both plants integrate a control step with it: at the 20 ms control period one step
// of order 7 is as accurate as RK4 at 2 ms (ten steps, 40 evaluations).
// Coefficients as tabulated in OrdinaryDiffEq.jl's Vern7Tableau (double precision);
// tests/plant/verner7_test.cc measures the order.
#include <algorithm>
#include <cmath>

#include "plant/equal_substeps.h"

namespace biped::verner7 {

// c_i, a_ij (only the nonzero ones are used), b_j, and b_j − b̂_j for the estimate.
constexpr double c2 = 0.005, c3 = 0.10888888888888888, c4 = 0.16333333333333333, c5 = 0.4555,
                 c6 = 0.6095094489978381, c7 = 0.884, c8 = 0.925;
constexpr double a21 = 0.005;
constexpr double a31 = -1.07679012345679, a32 = 1.185679012345679;
constexpr double a41 = 0.04083333333333333, a43 = 0.1225;
constexpr double a51 = 0.6389139236255726, a53 = -2.455672638223657, a54 = 2.272258714598084;
constexpr double a61 = -2.6615773750187572, a63 = 10.804513886456137, a64 = -8.3539146573962,
                 a65 = 0.820487594956657;
constexpr double a71 = 6.067741434696772, a73 = -24.711273635911088, a74 = 20.427517930788895,
                 a75 = -1.9061579788166472, a76 = 1.006172249242068;
constexpr double a81 = 12.054670076253203, a83 = -49.75478495046899, a84 = 41.142888638604674,
                 a85 = -4.461760149974004, a86 = 2.042334822239175, a87 = -0.09834843665406107;
constexpr double a91 = 10.138146522881808, a93 = -42.6411360317175, a94 = 35.76384003992257,
                 a95 = -4.3480228403929075, a96 = 2.0098622683770357, a97 = 0.3487490460338272,
                 a98 = -0.27143900510483127;
constexpr double a101 = -45.030072034298676, a103 = 187.3272437654589, a104 = -154.02882369350186,
                 a105 = 18.56465306347536, a106 = -7.141809679295079, a107 = 1.3088085781613787;
constexpr double b1 = 0.04715561848627222, b4 = 0.25750564298434153, b5 = 0.26216653977412624,
                 b6 = 0.15216092656738558, b7 = 0.4939969170032485, b8 = -0.29430311714032503,
                 b9 = 0.08131747232495111;
constexpr double e1 = 0.002547011879931045, e4 = -0.00965839487279575, e5 = 0.04206470975639691,
                 e6 = -0.0666822437469301, e7 = 0.2650097464621281, e8 = -0.29430311714032503,
                 e9 = 0.08131747232495111, e10 = -0.02029518466335628;

// Advances y (N values) by h with f(const double* y, double* dydt) (time-independent:
// the torque is held over the step). k1 = f(y) is passed in (the caller may have it).
// Writes the new state to y1 and, if `err` is non-null, the estimate of the local
// error of each component to err (one more evaluation).
template <int N, class F>
void step(F&& f, const double* y, const double* k1, double h, double* y1, double* err) {
  double k2[N], k3[N], k4[N], k5[N], k6[N], k7[N], k8[N], k9[N], t[N];
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * a21 * k1[i];
  f(t, k2);
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
  f(t, k3);
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * (a41 * k1[i] + a43 * k3[i]);
  f(t, k4);
  for (int i = 0; i < N; ++i) t[i] = y[i] + h * (a51 * k1[i] + a53 * k3[i] + a54 * k4[i]);
  f(t, k5);
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a61 * k1[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
  f(t, k6);
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
  f(t, k7);
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a81 * k1[i] + a83 * k3[i] + a84 * k4[i] + a85 * k5[i] + a86 * k6[i] +
                       a87 * k7[i]);
  f(t, k8);
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a91 * k1[i] + a93 * k3[i] + a94 * k4[i] + a95 * k5[i] + a96 * k6[i] +
                       a97 * k7[i] + a98 * k8[i]);
  f(t, k9);
  for (int i = 0; i < N; ++i)
    y1[i] = y[i] + h * (b1 * k1[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i] + b7 * k7[i] +
                        b8 * k8[i] + b9 * k9[i]);
  if (!err) return;
  double k10[N];
  for (int i = 0; i < N; ++i)
    t[i] = y[i] + h * (a101 * k1[i] + a103 * k3[i] + a104 * k4[i] + a105 * k5[i] +
                       a106 * k6[i] + a107 * k7[i]);
  f(t, k10);
  for (int i = 0; i < N; ++i)
    err[i] = h * (e1 * k1[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i] + e8 * k8[i] +
                  e9 * k9[i] + e10 * k10[i]);
}

// The substep of rk::integrate.
template <int N, class F>
struct Stepper {
  F& f;
  static constexpr double kHalving = 128.0;
  static constexpr int kOrder = 6;  // of the error estimate
  int start(const double*) { return 0; }
  void restart() {}
  int step(const double* ys, double h, double* next, double* err) {
    double k1[N];
    f(ys, k1);
    verner7::step<N>(f, ys, k1, h, next, err);
    return 10;
  }
};

// Integrates y over `dt` in n equal substeps of step(), n chosen by its error estimate
// (rk::integrate, equal_substeps.h; error ~ h^7). Returns false if n would exceed max_n
// (y is then left unchanged).
template <int N, class F>
bool integrate(F&& f, double* y, double dt, double tol, int* n, int min_n, int max_n,
               long* evaluations) {
  Stepper<N, F> stepper{f};
  return rk::integrate<N>(stepper, y, dt, tol, n, min_n, max_n, evaluations);
}

// The same with substeps of unequal size (rk::integrateAdaptive, equal_substeps.h).
template <int N, class F>
bool integrateAdaptive(F&& f, double* y, double dt, double tol, int* n, int min_n, int max_n,
                       long* evaluations) {
  Stepper<N, F> stepper{f};
  return rk::integrateAdaptive<N>(stepper, y, dt, tol, n, min_n, max_n, evaluations);
}

}  // namespace biped::verner7
