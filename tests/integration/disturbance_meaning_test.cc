// Every disturbance means the same in training (a randomized draw), evaluation and
// scenarios: each reaches the one episode engine (control/episode.h) as the same
// Disturbances, and the same robot under the same noise moves the same way.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/control/episode.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/training_episode.h"
#include "biped/model/model_yaml.h"
#include "biped/scenario/runner.h"
#include "biped/scenario/scenario_spec.h"

namespace biped {
namespace {

BipedModel paper() { return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml"); }

// A scenario at a constant 6 kg with nothing randomized (the training draw below is
// told 6 kg, scale 1), and the training draw with the same disturbance.
struct Pair {
  scenario::ScenarioSpec scen;
  learn::EpisodeDraw draw;
};

Pair pairOf(const BipedModel& m) {
  Pair p;
  p.scen = scenario::parseScenario(
      "name: meaning\nduration: 2\ninitial: [0.02, -0.01, 0, 0]\n"
      "phase: {schedule: constant, mass: 6}\n",
      "meaning.yaml");
  p.draw.plant_model = m;
  return p;
}

// Runs the same command sequence on both episodes; the largest state difference.
double difference(EpisodeSpec a, const NoiseStreams& na, EpisodeSpec b, const NoiseStreams& nb) {
  Episode ea(a), eb(b);
  const State4 x0(0.02, -0.01, 0, 0);
  ea.reset(x0, na);
  eb.reset(x0, nb);
  double worst = 0.0;
  for (int k = 0; k < 60; ++k) {
    const Torque2 u(2.0 * std::sin(0.4 * k) - 5.0 * ea.observation().x[0], 0.0);
    const Torque2 v(2.0 * std::sin(0.4 * k) - 5.0 * eb.observation().x[0], 0.0);
    const StepResult ra = ea.step(u), rb = eb.step(v);
    if (ra.failed() || rb.failed()) return ra.failure == rb.failure ? worst : INFINITY;
    worst = std::max(worst, (ea.state() - eb.state()).cwiseAbs().maxCoeff());
    worst = std::max(worst, (ea.observation().x - eb.observation().x).cwiseAbs().maxCoeff());
    worst = std::max(worst, (ra.applied - rb.applied).cwiseAbs().maxCoeff());
  }
  return worst;
}

class Meaning : public ::testing::Test {
 protected:
  BipedModel m = paper();
  EpisodeSpec nominal = learn::nominalTrainingEpisode(m, PlantKind::kAnalytic, {}, m.control_dt, FailureBounds{});
  scenario::RunOptions options;
  void SetUp() override { options.plant_kind = PlantKind::kAnalytic; }
  EpisodeSpec scenarioEpisode(const scenario::ScenarioSpec& s) {
    State4 x0;
    return scenario::episodeSpec(s, m, m, 1, false, options, &x0);
  }
  EpisodeSpec trainingEpisode(const learn::EpisodeDraw& d) {
    EpisodeSpec e;
    learn::drawnTrainingEpisode(nominal, d, 6.0, e);
    return e;
  }
};

TEST_F(Meaning, TorqueNoise) {
  Pair p = pairOf(m);
  p.scen.actuation.torque_noise = 0.4;
  p.draw.torque_sigma = 0.4;
  const EpisodeSpec s = scenarioEpisode(p.scen), t = trainingEpisode(p.draw);
  EXPECT_EQ(s.disturbances.torque_noise_Nm, t.disturbances.torque_noise_Nm);
  // The scenario's torque stream and training's shared one, seeded alike: same motion.
  EXPECT_EQ(difference(s, NoiseStreams::two(Rng(1), Rng(2)), t, NoiseStreams::one(Rng(2))), 0.0);
  // The passive knee gets none in either.
  Episode e(s);
  e.reset(State4::Zero(), NoiseStreams::two(Rng(1), Rng(2)));
  EXPECT_EQ(e.step(Torque2::Zero()).applied[1], 0.0);
}

TEST_F(Meaning, SensorNoise) {
  Pair p = pairOf(m);
  p.scen.sensor_noise.sigma = {0.002, 0.002, 0.05, 0.05};
  p.draw.sensor_sigma = {0.002, 0.002, 0.05, 0.05};
  const EpisodeSpec s = scenarioEpisode(p.scen), t = trainingEpisode(p.draw);
  EXPECT_EQ(s.disturbances.sensor_sigma, t.disturbances.sensor_sigma);
  EXPECT_EQ(difference(s, NoiseStreams::two(Rng(5), Rng(2)), t, NoiseStreams::one(Rng(5))), 0.0);
}

TEST_F(Meaning, DelayAndLag) {
  Pair p = pairOf(m);
  p.scen.actuation.delay = 0.013;
  p.scen.actuation.lag = 0.006;
  p.draw.delay = 0.013;
  p.draw.lag = 0.006;
  const EpisodeSpec s = scenarioEpisode(p.scen), t = trainingEpisode(p.draw);
  EXPECT_EQ(s.disturbances.actuation.delay, t.disturbances.actuation.delay);
  EXPECT_EQ(s.disturbances.actuation.lag, t.disturbances.actuation.lag);
  EXPECT_EQ(difference(s, {}, t, {}), 0.0);
}

TEST_F(Meaning, Push) {
  Pair p = pairOf(m);
  scenario::Push push;
  push.time = 0.31;
  push.duration = 0.1;
  push.force = 6.0;
  p.scen.pushes.push_back(push);
  p.draw.push = true;
  p.draw.push_time = 0.31;
  p.draw.push_duration = 0.1;
  p.draw.push_force = 6.0;
  const EpisodeSpec s = scenarioEpisode(p.scen), t = trainingEpisode(p.draw);
  ASSERT_EQ(s.disturbances.pushes.size(), 1u);
  ASSERT_EQ(t.disturbances.pushes.size(), 1u);
  EXPECT_EQ(s.disturbances.pushes[0].start_s, t.disturbances.pushes[0].start_s);
  EXPECT_EQ(s.disturbances.pushes[0].end_s, t.disturbances.pushes[0].end_s);
  EXPECT_EQ(s.disturbances.pushes[0].force_N, t.disturbances.pushes[0].force_N);
  EXPECT_EQ(difference(s, {}, t, {}), 0.0);
}

TEST_F(Meaning, EvaluationIsTheUndisturbedEpisode) {
  const scenario::ScenarioSpec s = pairOf(m).scen;
  const EpisodeSpec e = scenarioEpisode(s), t = trainingEpisode(pairOf(m).draw);
  EXPECT_EQ(difference(e, {}, t, {}), 0.0);
  // The evaluator's episode of the same robot at 6 kg matches both.
  learn::EvalSpec spec;
  spec.episodes = 1;
  spec.duration = 1.0;
  spec.plant = PlantKind::kAnalytic;
  spec.trunk_mass = 6.0;
  spec.initial = Eigen::Vector4d::Zero();
  ZeroController zero;
  const Trajectory ev = learn::evaluationEpisode(m, zero, spec, 0);
  Episode ep(e);
  const EpisodeRun run = runEpisode(ep, zero, ev.samples[0].x, 1.0);
  ASSERT_EQ(ev.samples.size(), run.trajectory.samples.size());
  for (size_t i = 0; i < ev.samples.size(); ++i) EXPECT_EQ(ev.samples[i].x, run.trajectory.samples[i].x);
}

}  // namespace
}  // namespace biped
