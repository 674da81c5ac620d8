// Dormand–Prince 5(4) as transcribed: the solution converges at order 5, the error
// estimate at order 4 (local errors h^6 and h^5), on the smooth nonlinear test equation
// of rk_test_equation.h; the last stage is f at the new point (FSAL); and integrate() lands
// on dt, keeps its tolerance, adapts the substeps and costs 1 + 6 n evaluations.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/dormand_prince.h"
#include "rk_test_equation.h"

namespace biped {
namespace {

using rk_test::f;

double localError(double h, double* est) {
  const double* y0 = rk_test::kY0;
  double k1[4], y1[4], k7[4], err[4];
  f(y0, k1);
  dormand_prince::step<4>(f, y0, k1, h, y1, k7, err);
  return rk_test::stepError(h, y1, err, est);
}

TEST(DormandPrince, OrderOfTheSolutionAndOfTheEstimate) {
  double est1, est2;
  const double e1 = localError(0.2, &est1), e2 = localError(0.1, &est2);
  EXPECT_GT(std::log2(e1 / e2), 5.5) << e1 << " " << e2;        // local error ~ h^6
  EXPECT_NEAR(std::log2(est1 / est2), 5.0, 0.5) << est1 << " " << est2;  // estimate ~ h^5
}

TEST(DormandPrince, LastStageIsTheDerivativeAtTheNewPoint) {
  const double y0[4] = {0.3, -0.2, 1.0, 0.5};
  double k1[4], y1[4], k7[4], err[4], d[4];
  f(y0, k1);
  dormand_prince::step<4>(f, y0, k1, 0.05, y1, k7, err);
  f(y1, d);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(k7[i], d[i]);
}

TEST(DormandPrince, IntegrateLandsOnDtKeepsTheToleranceAndAdaptsSubsteps) {
  for (double tol : {1e-6, 1e-9, 1e-12}) {
    double y[4] = {0.0, 1.0, 1.0, 0.5};
    int n = 1;
    long evals = 0;
    ASSERT_TRUE(dormand_prince::integrate<4>(f, y, 1.0, tol, &n, 1, 4096, &evals));
    EXPECT_NEAR(y[0], std::sin(1.0), 100 * tol);
    EXPECT_NEAR(y[3], 1.0, 100 * tol);
    if (tol == 1e-12) EXPECT_GT(n, 8);
  }
  // One substep that passes costs 7 evaluations (the 7th is the next substep's first).
  double y[4] = {0.0, 1.0, 1.0, 0.5};
  int n = 1;
  long evals = 0;
  ASSERT_TRUE(dormand_prince::integrate<4>(f, y, 0.01, 1e-6, &n, 1, 4096, &evals));
  EXPECT_EQ(evals, 7);
  // A NaN derivative is refused, not integrated.
  auto bad = [](const double*, double* d) { d[0] = d[1] = d[2] = d[3] = NAN; };
  double z[4] = {0, 1, 1, 0.5};
  n = 1;
  EXPECT_FALSE(dormand_prince::integrate<4>(bad, z, 0.1, 1e-6, &n, 1, 64, &evals));
  EXPECT_EQ(z[1], 1.0);  // left unchanged
}

}  // namespace
}  // namespace biped
