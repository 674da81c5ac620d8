// The closed-loop radius of LQR behind delay and lag (control/actuation_margin.h):
// the textbook matrices where they exist, and the radius says what a small-amplitude
// run of the twin through the shared actuator does (decays below 1, grows above).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "biped/control/actuation_margin.h"
#include "biped/control/lqr.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/actuator.h"
#include "biped/plant/analytic_plant.h"

namespace biped {
namespace {

BipedModel paperModel() {
  BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  m.trunk.mass = 6.25;
  m.phase.schedule = ScheduleKind::kConstant;
  return m;
}

// The twin of `m` linearized at upright.
LinearModel uprightLinearization(const BipedModel& m) {
  AnalyticPlant p(m);
  p.reset(0.0, State4::Zero());
  return linearize(p);
}

double radius(const Eigen::MatrixXd& M) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(M, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(ClosedLoopRadius, MatchesTheTextbookMapsWithoutLagAndAtAWholeStepOfDelay) {
  const BipedModel m = paperModel();
  const LinearModel lin = uprightLinearization(m);
  const double dt = 0.02;
  const DiscreteModel d = discretizeZoh(lin, dt);
  const auto K = LqrController::design(m, 6.25, dt).gain();
  // No delay, no lag: Ad − Bd K.
  EXPECT_NEAR(closedLoopRadius(lin, K, dt, {}), radius(d.Ad - d.Bd * K), 1e-9);
  // One whole step of delay: z = (x, u_{k-1}), x' = Ad x + Bd u_{k-1}, u' = −K x.
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);
  M.block<4, 4>(0, 0) = d.Ad;
  M.block<4, 2>(0, 4) = d.Bd;
  M.block<2, 4>(4, 0) = -K;
  ActuationParams one;
  one.delay = {dt, dt};
  EXPECT_NEAR(closedLoopRadius(lin, K, dt, one), radius(M), 1e-9);
  // The nominal loop is stable; LQR's margin shrinks monotonically with the delay.
  double last = closedLoopRadius(lin, K, dt, {});
  EXPECT_LT(last, 1.0);
  for (double delay : {0.002, 0.004, 0.006, 0.008}) {
    ActuationParams a;
    a.delay = {delay, delay};
    const double r = closedLoopRadius(lin, K, dt, a);
    EXPECT_GT(r, last) << delay;
    last = r;
  }
}

// Largest |θ| over the last second of 3 s from a 1e-4 rad start through the actuator.
double tailAmplitude(const BipedModel& m, const Eigen::Matrix<double, 2, 4>& K, const ActuationParams& a) {
  AnalyticPlant p(m);
  p.reset(0.0, State4(1e-4, -1e-4, 0.0, 0.0));
  Actuator act(a);
  double worst = 0.0;
  for (int k = 0; k < 150; ++k) {
    const State4 x = p.state();
    act.command(p.time(), Torque2(-K * x));
    act.advance(p, 0.02);
    if (k >= 100) worst = std::max(worst, p.state().head<2>().cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(ClosedLoopRadius, PredictsWhetherTheTwinBehindTheActuatorDecaysOrGrows) {
  const BipedModel m = paperModel();
  const LinearModel lin = uprightLinearization(m);
  const auto K = LqrController::design(m, 6.25, 0.02).gain();
  struct Case { double delay, lag; };
  int stable = 0, unstable = 0;
  for (const Case c : {Case{0.002, 0.002}, Case{0.002, 0.004}, Case{0.0, 0.008}, Case{0.004, 0.008},
                       Case{0.006, 0.01}, Case{0.01, 0.015}, Case{0.012, 0.0}}) {
    ActuationParams a;
    a.delay = {c.delay, c.delay};
    a.lag = c.lag;
    const double r = closedLoopRadius(lin, K, 0.02, a);
    const double amp = tailAmplitude(m, K, a);
    if (r < 0.98) {
      ++stable;
      EXPECT_LT(amp, 1e-4) << "delay " << c.delay << " lag " << c.lag << " radius " << r;
    } else if (r > 1.02) {
      ++unstable;
      EXPECT_GT(amp, 1e-4) << "delay " << c.delay << " lag " << c.lag << " radius " << r;
    }
  }
  EXPECT_GE(stable, 2);
  EXPECT_GE(unstable, 2);
}


// Why the default policy survives less lag than LQR in the robustness benchmark (its
// base scenario holds 8.5 kg from t = 1.5 s): its prior is the LQR of each trunk-mass
// bin (8.25 kg at 8.5 kg), more aggressive there than LQR's one gain designed at the
// mid mass 6.25 kg, and the linear lag margins on the 8.5 kg plant say where each falls
// (measured: the policy survives 8 ms and falls at 10 ms, LQR survives 10 ms and falls
// at 12 ms; docs/learn.md).
// lagMargin (the library's, bisected) against a plain scan of the radius in 0.1 ms steps.
double scannedLagMargin(const LinearModel& lin, const Eigen::Matrix<double, 2, 4>& K, double dt) {
  double ok = 0;
  for (int i = 1; i <= 400; ++i) {
    ActuationParams a;
    a.lag = i * 1e-4;
    if (closedLoopRadius(lin, K, dt, a) >= 1.0) break;
    ok = a.lag;
  }
  return ok;
}

TEST(ClosedLoopRadius, AGainDesignedAtTheHeavyMassHasLessLagMarginThanTheMidMassGain) {
  BipedModel m = paperModel();
  m.trunk.mass = 8.5;
  m.ankle.coulomb = m.knee.coulomb = 0.0;
  const LinearModel lin = uprightLinearization(m);
  const double dt = 0.02;
  const double heavy = lagMargin(lin, LqrController::design(m, 8.25, dt).gain(), dt);
  const double mid = lagMargin(lin, LqrController::design(m, 6.25, dt).gain(), dt);
  EXPECT_GT(heavy, 0.008);  // 8.7 ms
  EXPECT_LT(heavy, 0.010);
  EXPECT_GT(mid, 0.010);  // 11.2 ms
  EXPECT_LT(mid, 0.012);
  for (double mass : {8.25, 6.25}) {
    const auto K = LqrController::design(m, mass, dt).gain();
    const double scanned = scannedLagMargin(lin, K, dt);
    EXPECT_GT(lagMargin(lin, K, dt), scanned);
    EXPECT_LE(lagMargin(lin, K, dt), scanned + 1e-4);
  }
}

// delayMargin (bisected) against a plain scan of the radius in 0.1 ms steps, on the
// paper's model at its middle mass (8.7 ms), and it shrinks behind a lag.
TEST(DelayMargin, BracketsAPlainScanOfTheRadius) {
  const BipedModel m = paperModel();
  const LinearModel lin = uprightLinearization(m);
  const double dt = 0.02;
  const auto K = LqrController::design(m, 6.25, dt).gain();
  double scanned = 0;
  for (int i = 1; i <= 400; ++i) {
    ActuationParams a;
    a.delay = {i * 1e-4, i * 1e-4};
    if (closedLoopRadius(lin, K, dt, a) >= 1.0) break;
    scanned = a.delay[0];
  }
  const double margin = delayMargin(lin, K, dt);
  EXPECT_GT(margin, scanned);
  EXPECT_LE(margin, scanned + 1e-4);
  EXPECT_GT(margin, 0.008);
  EXPECT_LT(margin, 0.0095);
  // The lag margin behind half that delay is below the lag margin without it.
  EXPECT_LT(lagMargin(lin, K, dt, 0.5 * margin), lagMargin(lin, K, dt));
}

}  // namespace
}  // namespace biped
