// The tabular learner's pieces: grids (the paper's Table 1, geometric, eigen), the
// Q-learning update itself, the policy file (round trip, refusal of damaged files),
// determinism and resume, the policy's fit to a model, the evaluator and the paper
// analysis. Tiny configs, so the whole file runs in seconds.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "biped/control/lqr.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"
#include "biped/learn/evaluator.h"
#include "biped/learn/paper_analysis.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/train_seeds.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/linearize.h"

namespace biped::learn {
namespace {

BipedModel paperModel(std::vector<std::string> sets = {}) {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml", sets);
}

StateGrid paperGrid() {
  const TrainConfig c = TrainConfig::paper();
  std::array<std::vector<double>, 4> e;
  for (int i = 0; i < 4; ++i) e[i] = c.axes[i].resolve();
  return StateGrid(c.coordinates, e);
}

// A few hundred short episodes on a small grid: a second or less.
TrainConfig tinyConfig() {
  TrainConfig c = TrainConfig::defaults();
  c.planning = PlanningSpec{};  // the episodes' own mechanism, without planning sweeps
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning
  c.check.every = 10000;
  c.progress_every = 1000;
  c.check.randomized = 0;
  c.episodes = 300;
  c.max_steps = 100;
  c.axes[0] = {6, 0.1, 1.3, {}};
  c.axes[1] = {6, 0.05, 1.3, {}};
  c.axes[2] = {3, 0.06, 1.0, {}};  // 2 edges: multilinear needs them
  c.axes[3] = {3, 0.1, 1.0, {}};
  c.check = {100, 5, {4.0, 8.5}, true};
  c.progress_every = 50;
  c.seed = 11;
  return c;
}

TEST(StateGrid, PaperTable1Has162BoxesAtTheTableEdges) {
  const StateGrid g = paperGrid();
  EXPECT_EQ(g.cells(), 162u);
  EXPECT_EQ(g.binsOf(0), 6u);  // θ1
  EXPECT_EQ(g.binsOf(1), 3u);  // θ2
  EXPECT_EQ(g.binsOf(2), 3u);  // ω1
  EXPECT_EQ(g.binsOf(3), 3u);  // ω2
  // θ1 = 0.15 lies in (0.11, 0.21): the 5th of 6 boxes; θ1 = -0.3 in the first.
  EXPECT_EQ(g.bins(g.cell(State4(0.15, 0, 0, 0), 8.5))[0], 4u);
  EXPECT_EQ(g.bins(g.cell(State4(-0.3, 0, 0, 0), 8.5))[0], 0u);
  EXPECT_EQ(g.bins(g.cell(State4(0, 0.2, 0, 0), 8.5))[1], 2u);
  EXPECT_EQ(g.bins(g.cell(State4(0, 0, -2.5, 0), 8.5))[2], 0u);
  EXPECT_EQ(g.bins(g.cell(State4(0, 0, 0, 1.0), 8.5))[3], 1u);
  // Distinct boxes get distinct cells, every cell index is reachable.
  std::vector<bool> seen(g.cells(), false);
  const double t1[] = {-0.3, -0.15, -0.05, 0.05, 0.15, 0.3}, t2[] = {-0.2, 0, 0.2},
               w1[] = {-3, 0, 3}, w2[] = {-2, 0, 2};
  for (double a : t1)
    for (double b : t2)
      for (double c : w1)
        for (double d : w2) seen[g.cell(State4(a, b, c, d), 8.5)] = true;
  EXPECT_EQ(std::count(seen.begin(), seen.end(), true), 162);
}

TEST(StateGrid, GeometricEdgesAreSymmetricAndGrowByTheRatio) {
  const GridAxisSpec even{8, 0.1, 1.5, {}};
  const auto e = even.resolve();
  ASSERT_EQ(e.size(), 7u);  // 8 bins
  EXPECT_DOUBLE_EQ(e[3], 0.0);
  EXPECT_DOUBLE_EQ(e.back(), 0.1);
  for (size_t i = 0; i < e.size(); ++i) EXPECT_NEAR(e[i], -e[e.size() - 1 - i], 1e-15);
  EXPECT_NEAR((e[5] - e[4]) / (e[4] - e[3]), 1.5, 1e-12);
  EXPECT_NEAR((e[6] - e[5]) / (e[5] - e[4]), 1.5, 1e-12);
  const GridAxisSpec odd{5, 1.0, 1.0, {}};  // uniform, a central bin around 0
  const auto o = odd.resolve();
  ASSERT_EQ(o.size(), 4u);
  EXPECT_DOUBLE_EQ(o[2], 0.5);
  EXPECT_DOUBLE_EQ(o[3], 1.0);
  EXPECT_THROW((GridAxisSpec{0, 0, 1, {0.2, 0.1}}.resolve()), std::invalid_argument);
}

TEST(StateGrid, EigenCoordinatesDecoupleTheLinearizedPlant) {
  const BipedModel m = paperModel();
  std::vector<double> ev;
  const Eigen::Matrix4d T = eigenTransform(m, 8.5, &ev);
  // NOTES §1: unstable poles 41.7 and 5.0 1/s at 8.5 kg.
  ASSERT_EQ(ev.size(), 4u);
  EXPECT_NEAR(ev[0], 41.7, 0.1);
  EXPECT_NEAR(ev[1], 5.0, 0.05);
  EXPECT_LT(ev[2], 0.0);
  AnalyticPlant p(m);
  p.reset(0, State4::Zero());
  const LinearModel lin = linearize(p);
  const Eigen::Matrix4d D = T * lin.A * T.inverse();
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(D(i, i), ev[i], 1e-6 * std::fabs(ev[i]) + 1e-6);
    for (int j = 0; j < 4; ++j)
      if (i != j) EXPECT_LT(std::fabs(D(i, j)), 1e-6 * std::fabs(ev[0])) << i << "," << j;
  }
}

TEST(QLearning, OneEpisodeOfThePaperIsExactlyTheUpdateRule) {
  // Paper config, one episode: every non-failing step has r = 0 and Q = 0 everywhere,
  // so only the failing step changes the table: Q[s,a] = 0 + α (−1 − 0) = −α.
  TrainConfig c = TrainConfig::paper();
  c.episodes = 1;
  c.epsilon = {0.0, 0.0, ScheduleShape::kConstant, 1.0};
  c.alpha = {0.4, 0.4, ScheduleShape::kConstant, 1.0};
  Trainer t(c, paperModel());
  const EpisodeStats st = t.step();
  EXPECT_TRUE(st.failed);
  EXPECT_LE(st.steps, 3);  // NOTES §1: nothing survives a second step
  const auto& v = t.table().values();
  EXPECT_EQ(std::count(v.begin(), v.end(), -0.4f), 1);
  EXPECT_EQ(std::count(v.begin(), v.end(), 0.0f), static_cast<long>(v.size()) - 1);
  EXPECT_EQ(t.envSteps(), st.steps);
}

TEST(QLearning, GreedyTiesGoToTheGentlestTorque) {
  QTable q(paperGrid(), makeActions({-10, -1, 0, 1, 10}, {0}));
  EXPECT_EQ(q.actions()[q.greedy(0)][0], 0.0);  // all equal: the zero torque
  q.row(0)[4] = 0.5f;
  EXPECT_EQ(q.actions()[q.greedy(0)][0], 10.0);
}

TEST(QLearning, ParabolicReadoutFindsTheVertexOfQuadraticValues) {
  // Values −(a − 0.3)² over uneven levels: the greedy level is 0.5, the vertex 0.3
  // exactly (a parabola through three points of a parabola is that parabola).
  QTable q(paperGrid(), makeActions({-10, -1, 0, 0.5, 1.5, 10}, {0}));
  for (size_t a = 0; a < q.actionCount(); ++a) {
    const double d = q.actions()[a][0] - 0.3;
    q.row(0)[a] = static_cast<float>(-d * d);
  }
  Features f;
  f.count = 1;
  f.row[0] = 0;
  f.weight[0] = 1.0f;
  EXPECT_EQ(q.command(f, false)[0], 0.5);  // the greedy level, nearest 0.3
  EXPECT_NEAR(q.command(f, true)[0], 0.3, 1e-6);
  // Its value there is the parabola's peak, 0: what a refined command backs up.
  EXPECT_NEAR(q.refinedMaxOf(q.row(0)), 0.0, 1e-6);
  EXPECT_NEAR(q.maxOf(q.row(0)), -0.04, 1e-6);
  // At the largest level there is no neighbour beyond it: the level itself.
  for (size_t a = 0; a < q.actionCount(); ++a) q.row(0)[a] = static_cast<float>(q.actions()[a][0]);
  EXPECT_EQ(q.command(f, true)[0], 10.0);
  // Knee levels: the ankle is refined among the actions of the greedy knee torque.
  QTable k(paperGrid(), makeActions({-1, 0, 1}, {-2, 2}));
  for (size_t a = 0; a < k.actionCount(); ++a) {
    const double da = k.actions()[a][0] + 0.25, dk = k.actions()[a][1] - 2.0;
    k.row(0)[a] = static_cast<float>(-da * da - dk * dk);
  }
  const Torque2 u = k.command(f, true);
  EXPECT_NEAR(u[0], -0.25, 1e-6);
  EXPECT_EQ(u[1], 2.0);
}

TEST(PolicyFile, RoundTripsAndRefusesDamagedFiles) {
  const BipedModel m = paperModel();
  Trainer t(tinyConfig(), m);
  t.run(100);
  const Policy p = t.policy();
  const std::string bytes = encodePolicy(p);
  const Policy back = decodePolicy(bytes, "p.qtable");
  EXPECT_EQ(back.table.values(), p.table.values());
  EXPECT_EQ(back.table.cells(), p.table.cells());
  EXPECT_EQ(back.info.model_hash, modelHashHex(m));
  EXPECT_EQ(encodePolicy(back), bytes);

  auto refusal = [&](const std::string& b) {
    try {
      decodePolicy(b, "p.qtable");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal(bytes.substr(0, bytes.size() / 2)).find("truncated"), std::string::npos);
  EXPECT_NE(refusal(bytes.substr(0, 12)).find("truncated"), std::string::npos);
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x20;
  EXPECT_NE(refusal(flipped).find("checksum"), std::string::npos);
  std::string header = bytes;
  header[40] ^= 0x01;  // inside the YAML header
  EXPECT_NE(refusal(header).find("checksum"), std::string::npos);
  EXPECT_NE(refusal("time,theta1\n0,0\n").find("not a biped policy"), std::string::npos);
  EXPECT_NE(refusal(bytes + "x").find("unexpected bytes"), std::string::npos);
  std::string version = bytes;
  version[8] = 9;
  EXPECT_NE(refusal(version).find("version 9"), std::string::npos);
}

TEST(PolicyFit, OtherModelWarnsNamingFieldsAndOtherDtIsRefused) {
  const BipedModel m = paperModel();
  Trainer t(tinyConfig(), m);
  t.run(10);
  const Policy p = t.policy();
  EXPECT_TRUE(checkPolicyFit(p, "p.qtable", m, 0.02).warnings.empty());
  const BipedModel other = paperModel({"ankle.damping=0.05", "trunk.mass=4"});
  const PolicyFit fit = checkPolicyFit(p, "p.qtable", other, 0.02);
  EXPECT_TRUE(fit.refusal.empty());
  ASSERT_EQ(fit.warnings.size(), 1u);
  EXPECT_NE(fit.warnings[0].find("ankle.damping (0.001 -> 0.05)"), std::string::npos) << fit.warnings[0];
  EXPECT_NE(fit.warnings[0].find("trunk.mass (8.5 -> 4)"), std::string::npos) << fit.warnings[0];
  EXPECT_EQ(fit.differing_fields, (std::vector<std::string>{"trunk.mass", "ankle.damping"}));
  EXPECT_NE(checkPolicyFit(p, "p.qtable", m, 0.01).refusal.find("dt = 0.02"), std::string::npos);
  const PolicyFit weak = checkPolicyFit(p, "p.qtable", paperModel({"ankle.torque_limit=5"}), 0.02);
  EXPECT_TRUE(weak.refusal.empty());
  EXPECT_EQ(weak.warnings.size(), 2u);  // clamped levels, and the differing field
}

TEST(Training, SameSeedSameBytesOtherSeedOtherBytes) {
  const BipedModel m = paperModel();
  auto bytes = [&](long seed) {
    TrainConfig c = tinyConfig();
    c.seed = seed;
    Trainer t(c, m);
    t.run(c.episodes);
    return encodePolicy(t.policy());
  };
  const std::string a = bytes(11);
  EXPECT_EQ(a, bytes(11));
  EXPECT_NE(a, bytes(12));
}

TEST(Training, ResumeFromACheckpointGivesTheUninterruptedBytes) {
  const BipedModel m = paperModel();
  for (double lambda : {0.0, 0.6}) {
    TrainConfig c = tinyConfig();
    c.lambda = lambda;
    Trainer whole(c, m);
    whole.run(c.episodes);
    Trainer first(c, m);
    first.run(137);  // mid-block, mid-check interval
    const std::string ck = first.checkpoint();
    Trainer second(c, m);
    second.restore(ck, "ck");
    EXPECT_EQ(second.episode(), 137);
    second.run(c.episodes);
    EXPECT_EQ(encodePolicy(second.policy()), encodePolicy(whole.policy())) << "lambda " << lambda;
    EXPECT_EQ(second.progress().size(), whole.progress().size());
    EXPECT_EQ(second.checkpoint(), whole.checkpoint());
    // A checkpoint of another config is refused.
    TrainConfig other = c;
    other.gamma = 0.9;
    Trainer wrong(other, m);
    EXPECT_THROW(wrong.restore(ck, "ck"), InputError);
    std::string bad = ck;
    bad[bad.size() / 3] ^= 1;
    Trainer damaged(c, m);
    EXPECT_THROW(damaged.restore(bad, "ck"), InputError);
  }
}

TEST(Training, ThreadsDoNotChangeTheResult) {
  const BipedModel m = paperModel();
  TrainConfig c = tinyConfig();
  c.episodes = 120;
  MultiTrainOptions one, two;
  one.threads = 1;
  two.threads = 2;
  auto a = trainSeeds(c, m, {3, 4, 5}, one);
  auto b = trainSeeds(c, m, {3, 4, 5}, two);
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(encodePolicy(a[i]->policy()), encodePolicy(b[i]->policy()));
}

TEST(TrainConfigFile, DefaultYamlIsTheBuiltInDefaultAndRoundTrips) {
  const std::string path = std::string(BIPED_SOURCE_DIR) + "/models/training/default.yaml";
  const TrainConfig file = loadTrainConfig(path);
  EXPECT_EQ(trainConfigToYaml(file), trainConfigToYaml(TrainConfig::defaults()));
  const std::string paper = std::string(BIPED_SOURCE_DIR) + "/models/training/paper.yaml";
  EXPECT_EQ(trainConfigToYaml(loadTrainConfig(paper)), trainConfigToYaml(TrainConfig::paper()));
  for (const TrainConfig& c : {TrainConfig::defaults(), TrainConfig::paper(), tinyConfig()}) {
    const std::string y = trainConfigToYaml(c);
    EXPECT_EQ(trainConfigToYaml(parseTrainConfig(y, "c.yaml")), y);
  }
}

TEST(TrainConfigFile, BadKeysAndValuesNameFileLineAndKey) {
  auto error = [](const std::string& text, std::vector<std::string> sets = {}) {
    try {
      parseTrainConfig(text, "t.yaml", sets);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(error("learning:\n  gama: 0.9\n"), "t.yaml:2: unknown key 'learning.gama' (did you mean 'learning.gamma'?)");
  EXPECT_NE(error("learning: {gamma: 1.5}\n").find("key 'learning.gamma'"), std::string::npos);
  EXPECT_NE(error("state: {coordinates: angles}\n").find("every axis must be given"), std::string::npos);
  EXPECT_NE(error("state:\n  mode1: {edges: [0.1, 0.0]}\n").find("t.yaml:2: key 'state.mode1.edges'"), std::string::npos);
  EXPECT_NE(error("", {"episodes=-3"}).find("key 'episodes'"), std::string::npos);
  EXPECT_EQ(error("", {"learning.gamma=0.9", "episodes=10"}), "accepted");
}

TEST(Evaluator, LqrBalancesZeroTorqueFallsAndThreadsAgree) {
  const BipedModel m = paperModel();
  EvalSpec s;
  s.episodes = 8;
  s.duration = 2.0;
  s.plant = PlantKind::kAnalytic;
  const LqrController lqr = LqrController::design(m, 6.25, 0.02);
  const EvalResult r = evaluateController(m, lqr, s);
  EXPECT_EQ(r.success_rate, 1.0);
  EXPECT_DOUBLE_EQ(r.mean_balance_time, 2.0);
  EXPECT_LT(r.amplitude_theta1, 0.01);
  s.threads = 2;
  const EvalResult r2 = evaluateController(m, lqr, s);
  for (size_t i = 0; i < r.outcomes.size(); ++i) EXPECT_EQ(r.outcomes[i].steps, r2.outcomes[i].steps);
  const EvalResult z = evaluateController(m, ZeroController(), s);
  EXPECT_EQ(z.success_rate, 0.0);
  EXPECT_TRUE(std::isnan(z.amplitude_theta1));
  EXPECT_GT(z.mean_balance_time, 0.0);
  EXPECT_LT(z.mean_balance_time, 2.0);
}

TEST(PaperAnalysis, NoPlusMinus10SequenceSurvivesAndTheKneeTakesTheTorque) {
  const BipedModel m = paperModel();
  const PaperAnalysis a =
      analysePaperSetting(m, 8.5, 0.02, {-10, 10}, FailureBounds{}, PlantKind::kAnalytic, 12, 20);
  ASSERT_EQ(a.unstable_poles.size(), 2u);
  EXPECT_NEAR(a.unstable_poles[0], 41.7, 0.1);
  EXPECT_NEAR(a.accel_per_torque[0], 50.0, 0.5);   // 1/(m1 l1²)
  EXPECT_NEAR(a.accel_per_torque[1], -50.0, 0.5);
  EXPECT_NEAR(a.one_step[1][1], -0.095, 0.005);    // +10 N m for 20 ms: θ2 ≈ −0.095 rad
  EXPECT_GT(a.two_step_min_theta2, 0.1046);
  EXPECT_LE(a.longest_from_upright, 2);
  EXPECT_LE(a.longest_from_random, 3);
  EXPECT_FALSE(a.depth_limited);
}

}  // namespace
}  // namespace biped::learn
