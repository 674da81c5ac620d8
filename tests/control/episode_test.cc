// The episode engine: each disturbance does what control/episode.h says, checked
// against hand-made references on the closed-form twin.
#include "biped/control/episode.h"

#include <gtest/gtest.h>

#include <cmath>

#include "biped/core/error.h"
#include "biped/model/model_yaml.h"

namespace biped {
namespace {

BipedModel paper() { return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml"); }

EpisodeSpec twin(const BipedModel& m) {
  EpisodeSpec s = EpisodeSpec::of(m, PlantKind::kAnalytic);
  s.carried = s.told = MassSchedule::constant(6.0);
  s.bounds = {INFINITY, INFINITY};  // open-loop motions here fall; the bounds test sets them
  return s;
}

TEST(Episode, WithoutDisturbancesItIsThePlantStepByStep) {
  const BipedModel m = paper();
  Episode ep(twin(m));
  auto ref = makePlant(PlantKind::kAnalytic, m);
  ref->setSchedule(MassSchedule::constant(6.0));
  const State4 x0(0.03, -0.02, 0.1, 0.0);
  ep.reset(x0);
  ref->reset(0.0, x0);
  for (int k = 0; k < 40; ++k) {
    const Torque2 u(std::sin(0.3 * k), 0.0);
    EXPECT_EQ(ep.observation().x, ref->state());  // no sensor noise: the state itself
    EXPECT_EQ(ep.observation().trunk_mass, 6.0);
    const StepResult r = ep.step(u);
    const Torque2 applied = ref->step(u, 0.02);
    ASSERT_FALSE(r.failed());
    EXPECT_EQ(r.applied, applied);
    EXPECT_EQ(ep.state(), ref->state());
    EXPECT_DOUBLE_EQ(ep.time(), (k + 1) * 0.02);
  }
}

TEST(Episode, TorqueNoiseActsOnActuatedJointsOnly) {
  BipedModel m = paper();
  ASSERT_EQ(m.knee.torque_limit, 0.0);  // the paper's passive knee
  EpisodeSpec s = twin(m);
  s.disturbances.torque_noise_Nm = 0.3;
  Episode ep(s);
  ep.reset(State4(0.01, 0.0, 0.0, 0.0), NoiseStreams::two(Rng(1), Rng(9)));
  Rng draws(9);
  for (int k = 0; k < 20; ++k) {
    const StepResult r = ep.step(Torque2(0.5, 0.0));
    EXPECT_DOUBLE_EQ(r.applied[0], 0.5 + 0.3 * draws.normal());  // one draw per step, the ankle's
    EXPECT_EQ(r.applied[1], 0.0);                                // no motor, no noise
  }
  // With a knee motor the knee draws its own noise after the ankle.
  m.knee.torque_limit = 5.0;
  Episode both(twin(m));
  EpisodeSpec s2 = twin(m);
  s2.disturbances.torque_noise_Nm = 0.3;
  both.reset(s2, State4::Zero(), NoiseStreams::two(Rng(1), Rng(9)));
  Rng d2(9);
  const StepResult r = both.step(Torque2::Zero());
  const double n0 = d2.normal(), n1 = d2.normal();
  EXPECT_DOUBLE_EQ(r.applied[0], 0.3 * n0);
  EXPECT_DOUBLE_EQ(r.applied[1], 0.3 * n1);
}

TEST(Episode, SensorNoiseThenQuantizationOnWhatTheControllerSees) {
  EpisodeSpec s = twin(paper());
  s.disturbances.sensor_sigma = {0.002, 0.0, 0.05, 0.05};
  s.disturbances.quantization_rad = 0.001;
  Episode ep(s);
  const State4 x0(0.0123, -0.0041, 0.2, -0.1);
  ep.reset(x0, NoiseStreams::one(Rng(4)));
  Rng r(4);
  const double n0 = r.normal(), n2 = r.normal(), n3 = r.normal();  // θ2 has no noise: no draw
  const State4 y = ep.observation().x;
  EXPECT_DOUBLE_EQ(y[0], 0.001 * std::round((x0[0] + 0.002 * n0) / 0.001));
  EXPECT_DOUBLE_EQ(y[1], 0.001 * std::round(x0[1] / 0.001));
  EXPECT_DOUBLE_EQ(y[2], x0[2] + 0.05 * n2);
  EXPECT_DOUBLE_EQ(y[3], x0[3] + 0.05 * n3);
  EXPECT_EQ(ep.state(), x0);  // the robot itself is untouched
}

TEST(Episode, DelayAndLagAreTheSharedActuators) {
  const BipedModel m = paper();
  EpisodeSpec s = twin(m);
  s.disturbances.actuation.delay = {0.013, 0.013};
  s.disturbances.actuation.lag = 0.007;
  Episode ep(s);
  ActuatedPlant ref(makePlant(PlantKind::kAnalytic, m), s.disturbances.actuation);
  ref.setSchedule(MassSchedule::constant(6.0));
  ep.reset(State4(0.02, -0.01, 0, 0));
  ref.reset(0.0, State4(0.02, -0.01, 0, 0));
  for (int k = 0; k < 50; ++k) {
    const Torque2 u(std::sin(0.7 * k) * 3.0, 0.0);
    ref.step(u, 0.02);
    ep.step(u);
    ASSERT_LT((ep.state() - ref.state()).norm(), 1e-12) << "step " << k;
  }
}

TEST(Episode, APushIsAForceOverExactlyItsInterval) {
  const BipedModel m = paper();
  EpisodeSpec s = twin(m);
  s.disturbances.pushes.push_back({0.013, 0.063, 4.0, Torque2::Zero()});
  Episode ep(s);
  ep.reset(State4::Zero());
  for (int k = 0; k < 4; ++k) ep.step(Torque2::Zero());
  // The hand-cut reference: the force on [0.013, 0.063) s.
  auto p = makePlant(PlantKind::kAnalytic, m);
  p->setSchedule(MassSchedule::constant(6.0));
  p->reset(0.0, State4::Zero());
  p->step(Torque2::Zero(), 0.013);
  p->setBodyForce(4.0);
  p->step(Torque2::Zero(), 0.007);
  p->step(Torque2::Zero(), 0.02);
  p->step(Torque2::Zero(), 0.02);
  p->step(Torque2::Zero(), 0.003);
  p->setBodyForce(0.0);
  p->step(Torque2::Zero(), 0.017);
  EXPECT_GT(ep.state().norm(), 1e-3);  // it moved the robot
  EXPECT_LT((ep.state() - p->state()).norm(), 1e-12);
}

TEST(Episode, FailsAtTheBoundsAndSaysWhich) {
  EpisodeSpec s = twin(paper());
  s.bounds = FailureBounds{};  // the paper's
  Episode ep(s);
  ep.reset(State4(0.3, 0.0, 0, 0));
  EXPECT_EQ(ep.failure(), Failure::kTheta1);
  ep.reset(State4(0.0, 0.2, 0, 0));
  EXPECT_EQ(ep.failure(), Failure::kTheta2);
  ep.reset(State4(0.2, 0.0, 0, 0));
  EXPECT_EQ(ep.failure(), Failure::kNone);
  StepResult r;
  for (int k = 0; k < 100 && !r.failed(); ++k) r = ep.step(Torque2::Zero());  // unactuated: it falls
  EXPECT_EQ(r.failure, Failure::kTheta1);
  EXPECT_STREQ(failureName(r.failure), "theta1");
}

TEST(Episode, ARunRecordsTheSameRowsAsTheRolloutAndItsRestartsAreExact) {
  const BipedModel m = paper();
  EpisodeSpec s = twin(m);
  s.disturbances.sensor_sigma = {0.001, 0.001, 0.02, 0.02};
  Episode ep(s);
  ZeroController zero;
  const EpisodeRun a = runEpisode(ep, zero, State4(0.01, 0, 0, 0), 0.5, NoiseStreams::one(Rng(3)));
  const EpisodeRun b = runEpisode(ep, zero, State4(0.01, 0, 0, 0), 0.5, NoiseStreams::one(Rng(3)));
  ASSERT_EQ(a.trajectory.samples.size(), 26u);  // 25 steps and the final state
  for (size_t i = 0; i < a.trajectory.samples.size(); ++i) {
    EXPECT_EQ(a.trajectory.samples[i].x, b.trajectory.samples[i].x);
    EXPECT_DOUBLE_EQ(a.trajectory.samples[i].t, 0.02 * i);
  }
  // A spec with another robot rebuilds the plant; the same robot keeps it.
  const Plant* before = &ep.plant();
  EpisodeSpec same = s;
  same.disturbances.torque_noise_Nm = 0.1;
  ep.reset(same, State4::Zero());
  EXPECT_EQ(&ep.plant(), before);
  EpisodeSpec other = s;
  other.model.trunk.length *= 1.1;
  ep.reset(other, State4::Zero());
  EXPECT_NE(ep.plant().model().trunk.length, m.trunk.length);
}

TEST(Episode, BadDisturbancesAreRefusedByName) {
  EpisodeSpec s = twin(paper());
  s.disturbances.torque_noise_Nm = -1.0;
  try {
    Episode ep(s);
    FAIL() << "accepted a negative torque noise";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("torque_noise_Nm"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace biped
