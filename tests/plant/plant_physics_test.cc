// Physics checks of the two plants: energy conservation, agreement between the
// Simbody plant and the closed-form twin, the paper model's poles and one-step
// response. Small inline models; no output snapshots.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "biped/model/model_yaml.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/linearize.h"
#include "biped/plant/simbody_plant.h"

namespace biped {
namespace {

BipedModel paperModel(std::vector<std::string> sets = {}) {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml", sets);
}

// A model exercising every term: distributed links, springs, dampers, Coulomb friction,
// armature on both joints, an actuated knee.
const char* const kRich = R"(
shank: {length: 0.25, mass: 0.8, com: 0.12, inertia: 0.004}
trunk: {length: 0.3, mass: 3.0, com: 0.18, inertia: 0.02}
ankle: {stiffness: 2.0, damping: 0.05, coulomb: 0.05, armature: 0.001, torque_limit: 10}
knee: {stiffness: 1.0, damping: 0.03, coulomb: 0.02, armature: 0.0005, torque_limit: 5}
)";

double energyDrift(Plant& p, const State4& x0, double duration) {
  p.reset(0.0, x0);
  const double e0 = p.energy();
  double worst = 0.0;
  for (int k = 0; k < std::lround(duration / 0.02); ++k) {
    p.step(Torque2::Zero(), 0.02);
    worst = std::max(worst, std::fabs(p.energy() - e0));
  }
  return worst / std::fabs(e0);
}

// Both plants from (0.02, 0.01, 0, 0) through the same switching open-loop torques for
// 15 control steps of 20 ms (0.3 s): the largest difference of the first `rows` state
// components (2: the angles; 4: angles and rates).
double openLoopWorst(Plant& a, Plant& b, int rows) {
  const State4 x0(0.02, 0.01, 0, 0);
  a.reset(0, x0);
  b.reset(0, x0);
  double worst = 0;
  for (int k = 0; k < 15; ++k) {
    const Torque2 tau(3.0 * std::sin(0.7 * k), -1.5 * std::cos(1.3 * k));
    a.step(tau, 0.02);
    b.step(tau, 0.02);
    worst = std::max(worst, (a.state() - b.state()).head(rows).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(PlantEnergy, ConservedUnforcedUndampedOver10s) {
  // Springs stay on (conservative); every dissipative term off.
  const std::vector<std::string> lossless = {"ankle.damping=0", "knee.damping=0",
                                             "ankle.coulomb=0", "knee.coulomb=0"};
  for (const std::string text : {std::string("paper"), std::string(kRich)}) {
    BipedModel m = text == "paper" ? paperModel(lossless) : parseModel(text, "rich.yaml", lossless);
    // Swinging through large angles (it falls from near upright and swings over).
    const State4 x0(2.6, 3.4, 0.5, -0.5);
    PlantOptions twin;
    twin.substep = 1e-4;
    AnalyticPlant a(m, twin);
    EXPECT_LT(energyDrift(a, x0, 10.0), 1e-6) << "twin, " << text.substr(0, 5);
    PlantOptions ref;
    ref.accuracy = 1e-10;
    SimbodyPlant s(m, ref);
    EXPECT_LT(energyDrift(s, x0, 10.0), 1e-6) << "simbody, " << text.substr(0, 5);
  }
}

TEST(PlantEnergy, SimbodyAndTwinMeasureTheSameEnergy) {
  BipedModel m = parseModel(kRich, "rich.yaml");
  AnalyticPlant a(m);
  SimbodyPlant s(m);
  const State4 x(0.3, -0.4, 1.2, -2.0);
  a.reset(0, x);
  s.reset(0, x);
  EXPECT_NEAR(a.energy(), s.energy(), 1e-10);
}

// `n` random states (angles within ±1.5 rad, rates ±4.5 rad/s) and torques (±6, ±3 N m)
// from `seed`, each handed to `fn`.
template <class Fn>
void forRandomPoints(int n, unsigned seed, Fn&& fn) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int i = 0; i < n; ++i) {
    const State4 x(u(rng), u(rng), 3 * u(rng), 3 * u(rng));
    const Torque2 tau(4 * u(rng), 2 * u(rng));
    fn(x, tau);
  }
}

TEST(PlantAgreement, DerivativesAgreeAtRandomStates) {
  BipedModel m = parseModel(kRich, "rich.yaml");
  AnalyticPlant a(m);
  SimbodyPlant s(m);
  forRandomPoints(20, 7, [&](const State4& x, const Torque2& tau) {
    EXPECT_LT((a.derivative(x, tau) - s.derivative(x, tau)).norm(), 1e-9);
  });
}

TEST(PlantAgreement, OpenLoopTorqueSequenceFor0p3s) {
  BipedModel m = parseModel(kRich, "rich.yaml");
  PlantOptions twin;
  twin.substep = 2.5e-4;
  PlantOptions ref;
  ref.accuracy = 1e-10;
  AnalyticPlant a(m, twin);
  SimbodyPlant s(m, ref);
  const double worst = openLoopWorst(a, s, 2);
  EXPECT_NEAR(s.time(), 0.3, 1e-12);  // lands exactly on the control times
  EXPECT_LT(worst, 1e-6);
}

// A torque gain g is the joint getting g N m per N m commanded: the same motion as the
// gain-free model driven by g τ, on both plants, and inverse dynamics gives τ back.
TEST(PlantAgreement, TorqueGainActsAsAScaledCommand) {
  const BipedModel plain = parseModel(kRich, "rich.yaml", {"ankle.torque_limit=100", "knee.torque_limit=100"});
  BipedModel gained = plain;
  gained.ankle.torque_gain = 1.3;
  gained.knee.torque_gain = 0.8;
  AnalyticPlant a(gained), a0(plain);
  SimbodyPlant s(gained);
  const auto in = dynamics::inertialOf<double>(gained, gained.trunk.mass);
  const auto ankle = dynamics::jointOf<double>(gained.ankle), knee = dynamics::jointOf<double>(gained.knee);
  forRandomPoints(10, 11, [&](const State4& x, const Torque2& tau) {
    const State4 d = a.derivative(x, tau);
    EXPECT_LT((d - a0.derivative(x, Torque2(1.3 * tau[0], 0.8 * tau[1]))).norm(), 1e-12);
    EXPECT_LT((d - s.derivative(x, tau)).norm(), 1e-9);
    EXPECT_GT((d - a0.derivative(x, tau)).norm(), 1e-3);  // the gain does act
    double back[2];
    dynamics::motorTorques(in, ankle, knee, x[0], x[1], x[2], x[3], d[2], d[3], back);
    EXPECT_NEAR(back[0], tau[0], 1e-9);
    EXPECT_NEAR(back[1], tau[1], 1e-9);
  });
}

TEST(PlantAgreement, TorqueIsClampedToTheLimits) {
  BipedModel m = paperModel();
  AnalyticPlant a(m);
  const Torque2 applied = a.step(Torque2(25.0, 3.0), 0.02);
  EXPECT_DOUBLE_EQ(applied[0], 10.0);
  EXPECT_DOUBLE_EQ(applied[1], 0.0);  // passive knee
}

TEST(PaperModel, UnstablePolesMatchNotes) {
  for (PlantKind kind : {PlantKind::kAnalytic, PlantKind::kSimbody}) {
    for (double mass : {8.5, 4.0}) {
      BipedModel m = paperModel({"trunk.mass=" + std::to_string(mass)});
      auto p = makePlant(kind, m);
      p->reset(0, State4::Zero());
      const auto poles = unstablePoles(linearize(*p).A);
      ASSERT_EQ(poles.size(), 2u);
      EXPECT_NEAR(poles[0], mass == 8.5 ? 41.7 : 29.3, 0.01 * poles[0]) << plantKindName(kind) << " " << mass;
      EXPECT_NEAR(poles[1], 5.0, 0.05) << plantKindName(kind) << " " << mass;
    }
  }
}

TEST(PaperModel, OneTenNewtonMetreStepMovesThetaByAboutPoint095) {
  BipedModel m = paperModel();
  for (PlantKind kind : {PlantKind::kAnalytic, PlantKind::kSimbody}) {
    auto p = makePlant(kind, m);
    p->reset(0, State4::Zero());
    p->step(Torque2(10.0, 0.0), 0.02);
    const State4 x = p->state();
    EXPECT_NEAR(x[0], 0.095, 0.003) << plantKindName(kind);
    EXPECT_NEAR(x[1], -0.095, 0.003) << plantKindName(kind);
    EXPECT_NEAR(x[2], 8.3, 0.4) << plantKindName(kind);
  }
}

TEST(PaperModel, PassiveKneeAnkleTorqueActsOnTheKneeMassOnly) {
  // Linearized at upright, θ̈1 = +50 τ, θ̈2 = −50 τ: 1/(m1 l1²), independent of the trunk.
  for (double mass : {4.0, 8.5}) {
    AnalyticPlant p(paperModel({"trunk.mass=" + std::to_string(mass)}));
    const LinearModel lin = linearize(p);
    EXPECT_NEAR(lin.B(2, 0), 50.0, 1e-4);
    EXPECT_NEAR(lin.B(3, 0), -50.0, 1e-4);
  }
}

}  // namespace
}  // namespace biped

namespace biped {
namespace {

TEST(PlantAgreement, BodyForcePushAgrees) {
  BipedModel m = parseModel(kRich, "rich.yaml");
  PlantOptions twin;
  twin.substep = 2.5e-4;
  PlantOptions ref;
  ref.accuracy = 1e-10;
  AnalyticPlant a(m, twin);
  SimbodyPlant s(m, ref);
  a.reset(0, State4(0.3, -0.2, 0, 0));
  s.reset(0, State4(0.3, -0.2, 0, 0));
  double worst = 0;
  for (int k = 0; k < 15; ++k) {
    const double f = (k >= 3 && k < 6) ? 20.0 : 0.0;  // a 60 ms push of 20 N
    a.setBodyForce(f);
    s.setBodyForce(f);
    a.step(Torque2::Zero(), 0.02);
    s.step(Torque2::Zero(), 0.02);
    worst = std::max(worst, (a.state() - s.state()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  // And the push did something: against an unpushed run.
  AnalyticPlant b(m, twin);
  b.reset(0, State4(0.3, -0.2, 0, 0));
  for (int k = 0; k < 15; ++k) b.step(Torque2::Zero(), 0.02);
  EXPECT_GT((b.state() - a.state()).norm(), 0.1);
}

}  // namespace
}  // namespace biped

namespace biped {
namespace {

TEST(PlantAgreement, TwinFastPathMatchesTheTemplatedEquations) {
  // AnalyticPlant folds constants and trigonometry; biped_dynamics.h is the reference
  // form that Ceres differentiates. Same model, same state, same answer.
  BipedModel m = parseModel(kRich, "rich.yaml");
  AnalyticPlant a(m);
  a.setBodyForce(7.0);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const auto p = dynamics::inertialOf<double>(m, m.trunk.mass);
  const auto ja = dynamics::jointOf<double>(m.ankle), jk = dynamics::jointOf<double>(m.knee);
  for (int i = 0; i < 50; ++i) {
    const State4 x(u(rng), u(rng), 3 * u(rng), 3 * u(rng));
    const Torque2 tau(2 * u(rng), u(rng));
    const double fx = 7.0;
    const double q2 = fx * m.trunk.com * std::cos(x[1]);
    const double extra1 = fx * m.shank.length * std::cos(x[0]) + q2;
    double acc[2];
    dynamics::accelerations(p, ja, jk, x[0], x[1], x[2], x[3], tau[0] + extra1, tau[1] + q2, acc);
    const State4 d = a.derivative(x, tau);
    EXPECT_NEAR(d[2], acc[0], 1e-9 * std::max(1.0, std::fabs(acc[0])));
    EXPECT_NEAR(d[3], acc[1], 1e-9 * std::max(1.0, std::fabs(acc[1])));
  }
}

}  // namespace
}  // namespace biped

namespace biped {
namespace {

// Both error-controlled integrators of our own, on both plants, follow Simbody's
// 1e-10 reference through a switching open-loop torque sequence (0.3 s) to well within
// what their tolerance asks.
TEST(PlantAgreement, Dp5AndVern7FollowTheReferenceOnBothPlants) {
  BipedModel m = parseModel(kRich, "rich.yaml");
  PlantOptions ref;
  ref.accuracy = 1e-10;
  for (const std::string integrator : {"vern7", "dp5"}) {
    for (PlantKind kind : {PlantKind::kSimbody, PlantKind::kAnalytic}) {
      PlantOptions o;
      o.integrator = integrator;
      o.accuracy = 1e-7;
      o.substep = 0.02;
      auto p = makePlant(kind, m, o);
      SimbodyPlant r(m, ref);
      const double worst = openLoopWorst(*p, r, 4);
      EXPECT_NEAR(p->time(), 0.3, 1e-12) << integrator << " " << plantKindName(kind);
      EXPECT_LT(worst, 1e-6) << integrator << " " << plantKindName(kind);
    }
  }
}

}  // namespace
}  // namespace biped
