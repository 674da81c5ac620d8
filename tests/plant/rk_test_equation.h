#pragma once
// The smooth nonlinear test equation both Runge–Kutta pairs' tests measure their order
// on (verner7_test.cc, dormand_prince_test.cc): y = (sin t, cos t, e^{-t}) from
// y' = (y1, -y0, -y2), plus y3' = y3² with y3(0) = 0.5 -> y3 = 0.5 / (1 - 0.5 t).
#include <cmath>

namespace biped::rk_test {

inline void f(const double* y, double* d) {
  d[0] = y[1];
  d[1] = -y[0];
  d[2] = -y[2];
  d[3] = y[3] * y[3];
}

constexpr double kY0[4] = {0.0, 1.0, 1.0, 0.5};

// The solution at time t from kY0.
inline void exact(double t, double* y) {
  y[0] = std::sin(t);
  y[1] = std::cos(t);
  y[2] = std::exp(-t);
  y[3] = 0.5 / (1 - 0.5 * t);
}

// The largest error of y1 (one step of h from kY0) against the solution, and the largest
// component of the step's error estimate `err` in *est.
inline double stepError(double h, const double* y1, const double* err, double* est) {
  double y[4];
  exact(h, y);
  double e = 0, es = 0;
  for (int i = 0; i < 4; ++i) {
    e = std::fmax(e, std::fabs(y1[i] - y[i]));
    es = std::fmax(es, std::fabs(err[i]));
  }
  *est = es;
  return e;
}

}  // namespace biped::rk_test
