#pragma once
// sin and cos together for the twin's inner loop: fdlibm's kernels (minimax to better
// than 1 ulp on [-π/4, π/4]) after a Cody–Waite reduction by π/2. About a third of
// libm's sincos call, inlined, no errno; within 2e-16 absolute of std::sin/std::cos
// for |x| <= 1e5 rad (tests/plant/fast_trig_test.cc), libm beyond that.
#include <cmath>
#include <cstdint>

namespace biped::trig {

// sin(r), cos(r) for |r| <= π/4 (fdlibm k_sin.c, k_cos.c, without the tail term).
inline double kernelSin(double r) {
  const double z = r * r, v = z * r;
  const double p = 8.33333333332248946124e-03 +
                   z * (-1.98412698298579493134e-04 +
                        z * (2.75573137070700676789e-06 +
                             z * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10)));
  return r + v * (-1.66666666666666324348e-01 + z * p);
}

inline double kernelCos(double r) {
  const double z = r * r;
  const double p =
      z * (4.16666666666666019037e-02 +
           z * (-1.38888888888741095749e-03 +
                z * (2.48015872894767294178e-05 +
                     z * (-2.75573143513906633035e-07 +
                          z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11)))));
  const double hz = 0.5 * z, w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + z * p);  // 1 - z/2 + z·p, rounded once
}

inline void sinCos(double x, double* s, double* c) {
  if (!(std::fabs(x) <= 1e5)) {  // large or non-finite: libm's full reduction
    *s = std::sin(x);
    *c = std::cos(x);
    return;
  }
  // q = nearest integer to x·2/π (the 1.5·2^52 trick rounds to nearest); π/2 in two
  // parts, the first with 33 bits so q·pio2_1 is exact for |q| < 2^20.
  constexpr double kInvPio2 = 6.36619772367581382433e-01;
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_1t = 6.07710050650619224932e-11;
  constexpr double kRound = 6755399441055744.0;  // 1.5 · 2^52
  const double q = (x * kInvPio2 + kRound) - kRound;
  const double r = (x - q * kPio2_1) - q * kPio2_1t;
  const double ks = kernelSin(r), kc = kernelCos(r);
  switch (static_cast<int64_t>(q) & 3) {
    case 0: *s = ks; *c = kc; break;
    case 1: *s = kc; *c = -ks; break;
    case 2: *s = -ks; *c = -kc; break;
    default: *s = -kc; *c = ks; break;
  }
}

}  // namespace biped::trig
