// The actuator between command and joint (plant/actuator.h): a delay of whole or
// fractional control steps is the same motion as the undelayed plant driven by the
// shifted commands; per-joint delays act per joint; the lag's mean output over a step
// is the closed-form one; plants refuse a negative delay; the model file carries
// delays without changing the text of models that have none.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/core/error.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/actuator.h"
#include "biped/plant/analytic_plant.h"

namespace biped {
namespace {

BipedModel paperModel(std::vector<std::string> sets = {}) {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml", sets);
}

// A command sequence that switches every step (what a table policy does).
Torque2 command(int k) { return Torque2(std::sin(0.7 * k) * 3.0, std::cos(0.3 * k) * 2.0); }

TEST(Actuator, WholeStepDelayIsTheShiftedCommandSequence) {
  const BipedModel m = paperModel({"knee.torque_limit=5"});
  BipedModel delayed = m;
  delayed.ankle.delay = delayed.knee.delay = 0.04;  // two control steps
  auto a = makePlant(PlantKind::kAnalytic, delayed);
  AnalyticPlant b(m);
  ASSERT_NE(dynamic_cast<ActuatedPlant*>(a.get()), nullptr);
  const State4 x0(0.01, -0.02, 0.0, 0.1);
  a->reset(0, x0);
  b.reset(0, x0);
  for (int k = 0; k < 60; ++k) {
    a->step(command(k), 0.02);
    b.step(k >= 2 ? command(k - 2) : Torque2::Zero(), 0.02);
    ASSERT_LT((a->state() - b.state()).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;  // same arithmetic
  }
  EXPECT_NEAR(a->time(), 1.2, 1e-12);
}

TEST(Actuator, FractionalDelaySwitchesInsideTheStepPerJoint) {
  const BipedModel m = paperModel({"knee.torque_limit=5"});
  BipedModel delayed = m;
  delayed.ankle.delay = 0.006;  // 0.3 of a step
  delayed.knee.delay = 0.025;   // 1.25 steps
  auto a = makePlant(PlantKind::kAnalytic, delayed);
  AnalyticPlant b(m);
  const State4 x0(0.0, 0.01, 0.05, 0.0);
  a->reset(0, x0);
  b.reset(0, x0);
  auto at = [](int k) { return k >= 0 ? command(k) : Torque2::Zero(); };
  for (int k = 0; k < 40; ++k) {
    a->step(command(k), 0.02);
    // Reference: [0, 0.005) knee u_{k-2}, ankle u_{k-1}; [0.005, 0.006) knee u_{k-1},
    // ankle u_{k-1}; [0.006, 0.02) knee u_{k-1}, ankle u_k.
    if (k == 0) {
      b.step(Torque2::Zero(), 0.006);  // no earlier knee command to switch from
    } else {
      b.step(Torque2(at(k - 1)[0], at(k - 2)[1]), 0.005);
      b.step(Torque2(at(k - 1)[0], at(k - 1)[1]), 0.001);
    }
    b.step(Torque2(at(k)[0], at(k - 1)[1]), 0.014);
    ASSERT_LT((a->state() - b.state()).cwiseAbs().maxCoeff(), 1e-9) << "step " << k;
  }
}

TEST(Actuator, LagMeanOutputIsTheClosedForm) {
  // A step of 4 N m into a 10 ms lag: mean output over [0, h) is 4 (1 − τ/h (1 − e^(−h/τ))).
  ActuationParams p;
  p.lag = 0.01;
  Actuator act(p);
  AnalyticPlant plant(paperModel());
  plant.reset(0, State4::Zero());
  act.reset();
  act.command(0.0, Torque2(4.0, 0.0));
  const Torque2 mean = act.advance(plant, 0.02);
  EXPECT_NEAR(mean[0], 4.0 * (1 - 0.01 / 0.02 * (1 - std::exp(-2.0))), 1e-12);
  // The next step continues from the lag's state.
  const Torque2 next = act.advance(plant, 0.02);
  const double y = 4.0 * (1 - std::exp(-2.0));
  EXPECT_NEAR(next[0], 4.0 + (y - 4.0) * 0.5 * (1 - std::exp(-2.0)), 1e-12);
}

TEST(Actuator, ResetForgetsThePreviousEpisode) {
  BipedModel m = paperModel();
  m.ankle.delay = 0.03;
  auto p = makePlant(PlantKind::kAnalytic, m);
  p->reset(0, State4::Zero());
  for (int k = 0; k < 10; ++k) p->step(Torque2(5.0, 0.0), 0.02);
  p->reset(0, State4::Zero());
  p->step(Torque2(5.0, 0.0), 0.02);
  EXPECT_EQ(p->state(), State4::Zero());  // nothing acts during the first 30 ms
}

TEST(Actuator, PlantsRefuseANegativeDelay) {
  BipedModel m = paperModel();
  m.ankle.delay = -0.01;
  try {
    makePlant(PlantKind::kAnalytic, m);
    FAIL() << "accepted a negative delay";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ankle.delay"), std::string::npos) << e.what();
  }
}

TEST(Actuator, ModelFileCarriesDelaysAndLeavesOtherModelsUnchanged) {
  const BipedModel m = paperModel();
  EXPECT_EQ(modelToYaml(m).find("delay"), std::string::npos);
  const BipedModel d = paperModel({"ankle.delay=0.012"});
  EXPECT_DOUBLE_EQ(d.ankle.delay, 0.012);
  EXPECT_DOUBLE_EQ(parseModel(modelToYaml(d), "again").ankle.delay, 0.012);
  EXPECT_NE(modelHash(m), modelHash(d));
  EXPECT_EQ(differingFields(m, d), std::vector<std::string>{"ankle.delay"});
}

}  // namespace
}  // namespace biped
