// The active-set solve on bounded parameters: the constrained optimum of small inline
// problems with known answers, a parameter released when the optimum is inside its
// box, and an equation-error fit that ends on a bound agreeing with the same fit
// with that parameter fixed there.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/identify/identify.h"
#include "identify/bounded_solve.h"
#include "identify_test_util.h"

namespace biped::identify {
namespace {

using testing::paper;

// r_i = a_i x0 + b_i x1 - y_i, one residual per functor.
struct Line {
  double a, b, y;
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = a * x[0] + b * x[1] - y;
    return true;
  }
};

ceres::Solver::Options tight() {
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-14;
  so.gradient_tolerance = 1e-16;
  return so;
}

TEST(BoundedSolve, ACorrelatedParameterOnItsBoundIsHeldAndTheRestReachTheConstrainedOptimum) {
  // Two nearly collinear columns; the unconstrained optimum has x0 = -1 < 0 (x0's box is
  // [0, inf), x1's too). The constrained optimum: x0 = 0, x1 the 1-D least squares.
  const ParameterSet ps = ParameterSet::of({Target::kAnkleDamping, Target::kKneeDamping});
  ceres::Problem problem;
  double x[2] = {0.5, 0.5};
  double sby = 0, sbb = 0;
  for (int i = 0; i < 50; ++i) {
    const double t = 0.1 * i;
    const Line l{1.0 + 0.01 * std::sin(t), 1.0 + 0.01 * std::cos(3 * t), 0.0};
    const double y = -1.0 * l.a + 3.0 * l.b + 0.001 * std::sin(7 * t);
    sby += l.b * y;
    sbb += l.b * l.b;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Line, 1, 2>(new Line{l.a, l.b, y}), nullptr, x);
  }
  ps.setBounds(problem, x);
  const BoundedSolve b = solveBounded(problem, x, ps, tight(), "== test");
  EXPECT_EQ(x[0], 0.0);
  EXPECT_NEAR(x[1], sby / sbb, 1e-10);
  EXPECT_EQ(b.held, 1);
  EXPECT_EQ(b.summary.termination_type, ceres::CONVERGENCE);
  EXPECT_NE(b.report.find("held on a bound"), std::string::npos);
}

// r0 = x0 + x1 - 3, r1 = x1 - 2: the optimum (1, 2) is inside the box. From (0.5, 6)
// with the steps kept short (a small trust region), x0 reaches its bound while x1 is
// still above 3 and would stay clipped there: it is held, then released.
struct Pair {
  template <typename T>
  bool operator()(const T* x, T* r) const {
    r[0] = x[0] + x[1] - 3.0;
    r[1] = x[1] - 2.0;
    return true;
  }
};

TEST(BoundedSolve, AParameterHeldOnTheWayIsReleasedWhenTheOptimumIsInside) {
  const ParameterSet ps = ParameterSet::of({Target::kAnkleDamping, Target::kKneeDamping});
  ceres::Problem problem;
  double x[2] = {0.5, 6.0};
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Pair, 2, 2>(new Pair), nullptr, x);
  ps.setBounds(problem, x);
  ceres::Solver::Options so = tight();
  so.initial_trust_region_radius = 0.05;
  so.max_trust_region_radius = 0.05;
  so.max_num_iterations = 20000;  // the short steps converge slowly
  const BoundedSolve b = solveBounded(problem, x, ps, so, "== test");
  EXPECT_NEAR(x[0], 1.0, 1e-9);
  EXPECT_NEAR(x[1], 2.0, 1e-9);
  EXPECT_EQ(b.held, 0);
  EXPECT_GE(b.solves, 3) << b.report;  // free, x0 held, released
  EXPECT_NE(b.report.find("(1 held on a bound)"), std::string::npos) << b.report;
  EXPECT_EQ(b.summary.termination_type, ceres::CONVERGENCE);
}

TEST(BoundedSolve, AnEquationErrorFitOnABoundAgreesWithTheFitWithThatParameterFixedThere) {
  // The logged ankle torque lacks 0.05 omega1: the data ask for an ankle damping of
  // -0.05 N m s/rad, so the fit ends on its bound 0. The other terms must then be the
  // fit of the same log with ankle.damping fixed at 0.
  const BipedModel truth = paper({"ankle.stiffness=2.5", "ankle.damping=0", "knee.damping=0.03"});
  const RecordResult rec = record(truth, testing::recording(10, 0.001, 4));
  MotionLog log = testing::asMotionLog(rec.measured, true);
  for (size_t i = 0; i < log.size(); ++i) log.tau1[i] -= 0.05 * log.omega1[i];
  const BipedModel prior = paper({"ankle.damping=0"});
  const std::vector<PreparedLog> logs = {prepareLog(log, prior, DifferentiatorOptions{})};
  IdentifyOptions with;
  with.method = FitMethod::kEquation;
  with.validate_model = false;
  with.fit = {Target::kAnkleStiffness, Target::kAnkleDamping, Target::kKneeDamping};
  IdentifyOptions without = with;
  without.fit = {Target::kAnkleStiffness, Target::kKneeDamping};
  const IdentifyResult a = identify(prior, logs, with), b = identify(prior, logs, without);
  EXPECT_EQ(a.final().values[1], 0.0);
  EXPECT_TRUE(a.final().uncertainty.params[1].at_bound);
  EXPECT_NEAR(a.final().values[0], b.final().values[0], 1e-7 * b.final().values[0]);
  EXPECT_NEAR(a.final().values[2], b.final().values[1], 1e-7 * b.final().values[1]);
  EXPECT_TRUE(a.final().converged);
}

}  // namespace
}  // namespace biped::identify
