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

TEST(Verner7, IntegrateLandsOnDtKeepsTheToleranceAndAdaptsSubsteps) {
  for (double tol : {1e-6, 1e-9, 1e-12}) {
    double y[4] = {0.0, 1.0, 1.0, 0.5};
    int n = 1;
    long evals = 0;
    ASSERT_TRUE(verner7::integrate<4>(f, y, 1.0, tol, &n, 1, 4096, &evals));
    EXPECT_NEAR(y[0], std::sin(1.0), 100 * tol);
    EXPECT_NEAR(y[3], 1.0, 100 * tol);
    EXPECT_EQ(evals % 10, 0);
    if (tol == 1e-12) EXPECT_GT(n, 1);
  }
  // A NaN derivative is refused, not integrated.
  auto bad = [](const double*, double* d) { d[0] = d[1] = d[2] = d[3] = NAN; };
  double y[4] = {0, 1, 1, 0.5};
  int n = 1;
  long evals = 0;
  EXPECT_FALSE(verner7::integrate<4>(bad, y, 0.1, 1e-6, &n, 1, 64, &evals));
  EXPECT_EQ(y[1], 1.0);  // left unchanged
  // min_n: at least that many substeps.
  n = 1;
  double z[4] = {0, 1, 1, 0.5};
  ASSERT_TRUE(verner7::integrate<4>(f, z, 0.1, 1e-3, &n, 8, 4096, &evals));
  EXPECT_GE(n, 8);
}

}  // namespace
}  // namespace biped
