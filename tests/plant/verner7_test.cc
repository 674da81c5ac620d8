// Verner 7(6) as transcribed: the solution converges at order 7, the error estimate at
// order 6 (local errors h^8 and h^7), on a smooth nonlinear test equation with a known
// solution; and integrate() lands on dt, keeps its tolerance, and adapts the substeps.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/verner7.h"
#include "rk_test_equation.h"

namespace biped {
namespace {

using rk_test::f;

double localError(double h, double* est) {
  const double* y0 = rk_test::kY0;
  double k1[4], y1[4], err[4];
  f(y0, k1);
  verner7::step<4>(f, y0, k1, h, y1, err);
  return rk_test::stepError(h, y1, err, est);
}

TEST(Verner7, OrderOfTheSolutionAndOfTheEstimate) {
  double est1, est2;
  const double e1 = localError(0.4, &est1), e2 = localError(0.2, &est2);
  // Local error at least ~ h^8 (order 7; this equation shows h^9), estimate ~ h^7.
  EXPECT_GT(std::log2(e1 / e2), 7.5) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(est1 / est2), 7.0, 0.5) << est1 << " " << est2;
  EXPECT_LT(e1, est1);  // the estimate bounds the error of the 7th-order solution here
}

// Equal substeps (integrate) and unequal ones (integrateAdaptive) each land on dt, keep
// the tolerance, adapt the substeps and refuse a NaN derivative, leaving y unchanged.
template <class Integrate>
void expectLandsOnDtAndKeepsTheTolerance(Integrate integrate) {
  for (double tol : {1e-6, 1e-9, 1e-12}) {
    double y[4] = {0.0, 1.0, 1.0, 0.5};
    int n = 1;
    long evals = 0;
    ASSERT_TRUE(integrate(f, y, 1.0, tol, &n, 1, 4096, &evals));
    EXPECT_NEAR(y[0], std::sin(1.0), 100 * tol);
    EXPECT_NEAR(y[1], std::cos(1.0), 100 * tol);
    EXPECT_NEAR(y[3], 1.0, 100 * tol);
    EXPECT_EQ(evals % 10, 0);
    if (tol == 1e-12) EXPECT_GT(n, 1);
  }
  auto bad = [](const double*, double* d) { d[0] = d[1] = d[2] = d[3] = NAN; };
  double y[4] = {0, 1, 1, 0.5};
  int n = 1;
  long evals = 0;
  EXPECT_FALSE(integrate(bad, y, 0.1, 1e-6, &n, 1, 64, &evals));
  EXPECT_EQ(y[1], 1.0);
}

TEST(Verner7, IntegrateLandsOnDtKeepsTheToleranceAndAdaptsSubsteps) {
  expectLandsOnDtAndKeepsTheTolerance([](auto&&... a) { return verner7::integrate<4>(a...); });
  // min_n: at least that many substeps.
  int n = 1;
  long evals = 0;
  double z[4] = {0, 1, 1, 0.5};
  ASSERT_TRUE(verner7::integrate<4>(f, z, 0.1, 1e-3, &n, 8, 4096, &evals));
  EXPECT_GE(n, 8);
}

TEST(Verner7, UnequalSubstepsLandOnDtAndKeepTheTolerance) {
  expectLandsOnDtAndKeepsTheTolerance(
      [](auto&&... a) { return verner7::integrateAdaptive<4>(a...); });
}

// A mass driven by 3 sin(2πt) N through a steep smoothed Coulomb term (1 N, tanh over
// 0.01 m/s): its rate crosses zero twice a second, each crossing a few ms of a 0.1 s step.
// Unequal substeps meet the same tolerance against a tight reference with fewer
// evaluations than equal ones.
TEST(Verner7, UnequalSubstepsResolveALocalCrossingCheaperThanEqualOnes) {
  auto g = [](const double* y, double* d) {
    d[0] = y[1];
    d[1] = 3.0 * std::sin(2 * M_PI * y[2]) - 1.0 * std::tanh(y[1] / 0.01);
    d[2] = 1.0;  // time
    d[3] = 0;
  };
  auto run = [&](bool unequal, double tol, long* evals) {
    double y[4] = {0.0, 0.0, 0.0, 0.0};
    int n = 1;
    *evals = 0;
    for (int k = 0; k < 20; ++k) {  // 2 s: four crossings
      const bool ok = unequal ? verner7::integrateAdaptive<4>(g, y, 0.1, tol, &n, 1, 1 << 16, evals)
                              : verner7::integrate<4>(g, y, 0.1, tol, &n, 1, 1 << 16, evals);
      EXPECT_TRUE(ok);
    }
    return y[0];
  };
  long e_ref, e_equal, e_unequal;
  const double ref = run(false, 1e-13, &e_ref);
  const double equal = run(false, 1e-6, &e_equal), unequal = run(true, 1e-6, &e_unequal);
  EXPECT_NEAR(equal, ref, 1e-4);
  EXPECT_NEAR(unequal, ref, 1e-4);
  EXPECT_LT(e_unequal, 0.7 * e_equal) << e_unequal << " vs " << e_equal;
}

}  // namespace
}  // namespace biped
