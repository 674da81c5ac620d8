// Planning sweeps (learning.planning): the update is the Q-learning update on the
// model's own transition; from no prior they make a small table balance where the
// same budget without them learns nothing; the recipe adapts to the robot's model.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/control/actuation_margin.h"
#include "biped/control/lqr.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"
#include "biped/plant/analytic_plant.h"
#include "learn/planning.h"

namespace biped::learn {
namespace {

BipedModel paperModel(std::vector<std::string> sets = {}) {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml", sets);
}

// A 16 x 16 x 4 x 4 table at one trunk mass, 11 levels, no filter, no pushes: the
// learning alone, from no prior, in a few seconds.
TrainConfig smallConfig() {
  TrainConfig c = TrainConfig::defaults();
  c.adapt_to_model = false;
  c.prior = Prior::kNone;
  c.episodes = 200;
  c.max_steps = 250;
  c.axes[0] = {16, 0.1, 1.2, {}};
  c.axes[1] = {16, 0.05, 1.2, {}};
  c.axes[2] = {4, 0.06, 1.0, {}};
  c.axes[3] = {4, 0.1, 1.0, {}};
  c.planning.states = PlanningStates::kSampled;  // the one-step sweep these tests were written on
  c.planning.horizon = 1;
  c.mass_axis = MassAxisSpec{};
  c.random_mass = false;
  c.ankle_levels = {-10, -4, -1.5, -0.5, -0.1, 0, 0.1, 0.5, 1.5, 4, 10};
  c.estimator = EstimatorSpec{};
  c.randomize = RandomizeSpec{};
  c.alpha = {1e-9, 1e-9, ScheduleShape::kConstant, 1.0};  // the episodes' own updates off: planning alone
  c.planning.every = 1;
  c.planning.alpha = {0.5, 0.5, ScheduleShape::kConstant, 1.0};
  c.check = {50, 20, {8.5}, true};
  c.check.initial = true;
  c.seed = 1;
  return c;
}

// gamma 0, alpha 1, a 4 x 4 x 3 x 3 grid of nodes: one sweep leaves every (node,
// action) at the reward of one control step from that node.
TrainConfig nodeBackupConfig() {
  TrainConfig c = smallConfig();
  c.axes[0] = {4, 0.02, 1.0, {}};
  c.axes[1] = {4, 0.02, 1.0, {}};
  c.axes[2] = {3, 0.02, 1.0, {}};
  c.axes[3] = {3, 0.02, 1.0, {}};
  c.gamma = 0.0;
  c.planning.states = PlanningStates::kNodes;
  c.planning.alpha = {1.0, 1.0, ScheduleShape::kConstant, 1.0};
  c.episodes = 1;
  c.check.every = 0;
  c.check.keep_best = false;
  return c;
}

// The reward of one control step of the twin from x under u and a trunk force (N),
// computed apart from the trainer: failure if x or the next state is outside the bounds.
double oneStepReward(const TrainConfig& c, AnalyticPlant& twin, const State4& x, const Torque2& u, double dt,
                     double force = 0.0) {
  twin.reset(0.0, x);
  twin.setBodyForce(force);
  twin.step(u, dt);
  const State4 x2 = twin.state();
  if (c.failure.violated(x2) || c.failure.violated(x)) return c.reward.failure;
  return -c.reward.angle_cost * (x2[0] * x2[0] + x2[1] * x2[1]) -
         c.reward.rate_cost * (x2[2] * x2[2] + x2[3] * x2[3]) - c.reward.torque_cost * u[0] * u[0];
}

TEST(Planning, FromNoPriorASmallTableLearnsToBalanceWhereEpisodesAloneDoNot) {
  const BipedModel m = paperModel();
  TrainConfig c = smallConfig();
  Trainer planned(c, m);
  planned.run(c.episodes);
  ASSERT_NE(planned.startCheck(), nullptr);
  EXPECT_EQ(planned.startCheck()->success[0], 0.0);  // the empty table falls
  double best = 0.0;
  for (const CheckRow& r : planned.checks()) best = std::max(best, r.success[0]);
  EXPECT_GE(best, 0.9);
  EXPECT_GT(planned.bestEpisode(), 0);
  c.planning.every = 0;
  c.alpha = {0.2, 0.05, ScheduleShape::kExponential, 1.0};  // the episodes learning on their own, same episodes
  Trainer episodes_only(c, m);
  episodes_only.run(c.episodes);
  for (const CheckRow& r : episodes_only.checks()) EXPECT_LT(r.success[0], 0.5) << "episode " << r.episode;
}

TEST(Planning, AveragedSweepsKeepEveryValueWithinTheRewardsBounds) {
  // Every reward is <= 0 (no step bonus) and >= the failure reward, so every true value
  // lies in [failure / (1 - gamma), 0]. The averaged sweep takes each value toward a
  // weighted mean of targets, so no value leaves that interval; the sampled
  // (semi-gradient) sweep of the same table from the same states has no such bound.
  const BipedModel m = paperModel();
  TrainConfig c = smallConfig();
  c.parabolic_readout = false;
  c.episodes = 60;
  c.check.every = 0;
  c.check.keep_best = false;
  c.planning.states = PlanningStates::kAveraged;
  Trainer averaged(c, m);
  averaged.run(c.episodes);
  const double lowest = c.reward.failure / (1.0 - c.gamma);
  float lo = 0.0f, hi = lowest;
  for (float v : averaged.table().values()) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  EXPECT_LE(hi, 0.0f);
  EXPECT_GE(lo, lowest);
  c.planning.states = PlanningStates::kSampled;
  Trainer sampled(c, m);
  sampled.run(c.episodes);
  float hi_sampled = lowest;
  for (float v : sampled.table().values()) hi_sampled = std::max(hi_sampled, v);
  EXPECT_GT(hi_sampled, 0.0f);
}

TEST(Planning, AHorizonBackupIsTheDiscountedReturnOfTheTablesOwnCommands) {
  // One box holding every state: the row's sample is upright itself. From an empty
  // table (which commands its gentlest level, 0 N m), one averaged sweep with alpha 1
  // and a horizon of 3 leaves Q(0, a) = r(a) + γ r(0) + γ² r(0) + γ³ · 0, each r the
  // reward of the twin's step, computed here apart from the trainer.
  const BipedModel m = paperModel();
  TrainConfig c = nodeBackupConfig();
  for (auto& axis : c.axes) axis = {1, 1.0, 1.0, {}};  // one bin: no edges
  c.interpolate = false;
  c.gamma = 0.9;
  c.planning.states = PlanningStates::kAveraged;
  c.planning.horizon = 3;
  c.parabolic_readout = false;
  Trainer t(c, m);
  t.run(1);
  const QTable& q = t.table();
  ASSERT_EQ(q.cells(), 1u);
  AnalyticPlant twin(m);
  const double dt = m.control_dt;
  for (size_t a = 0; a < q.actionCount(); ++a) {
    double ret = 0.0, discount = 1.0;
    State4 x = State4::Zero();
    bool failed = false;
    for (int k = 0; k < 3 && !failed; ++k) {
      const Torque2 u = k == 0 ? q.actions()[a] : Torque2::Zero();
      const double r = oneStepReward(c, twin, x, u, dt);
      twin.reset(0.0, x);
      twin.step(u, dt);
      x = twin.state();
      failed = c.failure.violated(x);
      ret += discount * r;
      discount *= c.gamma;
    }
    EXPECT_NEAR(q.row(0)[a], ret, 1e-6 * std::max(1.0, std::fabs(ret))) << "action " << a;
  }
}

TEST(Planning, NodeUpdateIsTheRewardOfTheModelsOwnStep) {
  // gamma 0 and alpha 1: one sweep leaves every (node, action) at the reward of one
  // control step of the twin from that node, computed here independently.
  const BipedModel m = paperModel();
  TrainConfig c = nodeBackupConfig();
  Trainer t(c, m);
  t.run(1);
  const QTable& q = t.table();
  AnalyticPlant twin(m);
  const double dt = m.control_dt;
  long checked = 0;
  for (size_t row = 0; row < q.cells(); ++row) {
    const State4 x = q.grid().stateOf(q.grid().rowCoordinates(row), m.trunk.mass);
    for (size_t a = 0; a < q.actionCount(); ++a) {
      const double r = oneStepReward(c, twin, x, q.actions()[a], dt);
      EXPECT_NEAR(q.row(row)[a], r, 1e-6 * std::max(1.0, std::fabs(r))) << "row " << row << " action " << a;
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<long>(q.cells() * q.actionCount()));
}

TEST(Planning, APushedRowsStepIsTheTwinsStepUnderTheTrunkForce) {
  // planning.push 1, one impulse: every (node, action) is the reward of the twin's step
  // with the trunk force +J/duration or −J/duration over the whole step.
  const BipedModel m = paperModel();
  TrainConfig c = nodeBackupConfig();
  c.planning.push = 1.0;
  c.randomize.push.impulse = {0.5, 0.5};
  c.randomize.push.duration = 0.1;
  Trainer t(c, m);
  t.run(1);
  const QTable& q = t.table();
  AnalyticPlant twin(m);
  long plus = 0, minus = 0;
  for (size_t row = 0; row < q.cells(); ++row) {
    const State4 x = q.grid().stateOf(q.grid().rowCoordinates(row), m.trunk.mass);
    if (c.failure.violated(x)) continue;
    const Torque2 u = q.actions()[0];
    const double rp = oneStepReward(c, twin, x, u, m.control_dt, 5.0),
                 rm = oneStepReward(c, twin, x, u, m.control_dt, -5.0);
    if (rp == rm) continue;  // both fail: the sign cannot be told
    const double v = q.row(row)[0];
    const double tol = 1e-6 * std::max(1.0, std::fabs(v));
    if (std::fabs(v - rp) < tol) ++plus;
    else if (std::fabs(v - rm) < tol) ++minus;
    else ADD_FAILURE() << "row " << row << ": " << v << " is neither " << rp << " nor " << rm;
  }
  EXPECT_GT(plus, 0);
  EXPECT_GT(minus, 0);
}

TEST(Planning, SameSeedSameBytesAndResumeGivesTheUninterruptedTable) {
  const BipedModel m = paperModel();
  TrainConfig c = smallConfig();
  c.episodes = 12;
  c.planning.every = 4;
  c.planning.sweeps = 2;
  c.check.every = 6;
  c.random_mass = true;  // the sweep draws masses from its own stream
  Trainer a(c, m), b(c, m);
  a.run(c.episodes);
  b.run(c.episodes);
  EXPECT_EQ(encodePolicy(a.policy()), encodePolicy(b.policy()));
  Trainer first(c, m);
  first.run(5);
  Trainer second(c, m);
  second.restore(first.checkpoint(), "ck");
  second.run(c.episodes);
  EXPECT_EQ(second.checkpoint(), a.checkpoint());
}

TEST(AdaptToModel, TheRecipeFollowsThePhaseMassesAndTheTorqueLimit) {
  TrainConfig d = TrainConfig::defaults();
  d.adapt_to_model = true;
  // The paper's robot: the values the recipe was written for.
  const TrainConfig paper = adaptToModel(d, paperModel());
  EXPECT_FALSE(paper.adapt_to_model);
  EXPECT_EQ(paper.mass_min, 4.0);
  EXPECT_EQ(paper.mass_max, 8.5);
  EXPECT_EQ(paper.mass_axis.min, 3.25);
  EXPECT_EQ(paper.mass_axis.max, 9.25);
  EXPECT_EQ(paper.check.masses, (std::vector<double>{4.0, 8.5}));
  EXPECT_EQ(paper.ankle_levels, d.ankle_levels);
  // Another robot: phases 12 and 30 kg (given the other way round), a 25 N m motor.
  const BipedModel other = paperModel({"phase.trunk_mass_double_support=30", "phase.trunk_mass_single_support=12",
                                       "ankle.torque_limit=25"});
  const TrainConfig o = adaptToModel(d, other);
  EXPECT_EQ(o.mass_min, 12.0);
  EXPECT_EQ(o.mass_max, 30.0);
  EXPECT_EQ(o.mass_axis.min, 9.0);
  EXPECT_EQ(o.mass_axis.max, 33.0);
  EXPECT_EQ(o.check.masses, (std::vector<double>{12.0, 30.0}));
  ASSERT_EQ(o.ankle_levels.size(), d.ankle_levels.size());
  for (size_t i = 0; i < d.ankle_levels.size(); ++i) EXPECT_DOUBLE_EQ(o.ankle_levels[i], 2.5 * d.ankle_levels[i]);
  // The torque cost per share of the motor's range stays: / 2.5².
  EXPECT_DOUBLE_EQ(o.reward.torque_cost, d.reward.torque_cost / 6.25);
  EXPECT_EQ(paper.reward.torque_cost, d.reward.torque_cost);
  // Resolved, the config reads back as it is (no second scaling).
  EXPECT_EQ(trainConfigToYaml(adaptToModel(parseTrainConfig(trainConfigToYaml(o), "c.yaml"), other)),
            trainConfigToYaml(o));
  // Off: untouched.
  d.adapt_to_model = false;
  EXPECT_EQ(trainConfigToYaml(adaptToModel(d, other)), trainConfigToYaml(d));
}

// The eigen modes' ranges follow how far the failure box reaches along each mode. The
// paper's robot is what they were written for: its box reaches 0.081 rad ± 2 % along
// every mode at any of its masses, and its ranges stay as written. Coulomb friction does
// not move the modes (its smoothed slope is no damping to design on): a rich leg
// (models/robots/rich_leg.yaml) with friction reaches as far as without, within 10 % of
// the paper's, and keeps the ranges. A knee with real viscous damping of 1 N m s/rad
// nearly locks: the box reaches about twice as far along the folding mode and a tenth as
// far along the fast stable one, those ranges follow, and in the grid's units the box's
// corner sits where the paper's does.
TEST(AdaptToModel, TheModesRangesFollowTheFailureBox) {
  TrainConfig d = TrainConfig::defaults();
  d.adapt_to_model = true;
  for (double mass : {4.0, 6.25, 8.5}) {
    const Eigen::Vector4d e = eigenExtents(paperModel(), mass, d.failure.theta1, d.failure.theta2);
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(e[k], 0.081, 0.02 * 0.081) << mass << " kg, mode " << k + 1;
  }
  const TrainConfig paper = adaptToModel(d, paperModel());
  for (int k = 0; k < 4; ++k) EXPECT_EQ(paper.axes[k].range, d.axes[k].range);

  const std::vector<std::string> rich = {
      "trunk.length=0.26",  "trunk.com=0.24",        "trunk.mass=7",        "trunk.inertia=0.02",
      "shank.length=0.22",  "shank.mass=1.2",        "shank.com=0.13",      "shank.inertia=0.004",
      "ankle.stiffness=0.8", "ankle.damping=0.05",   "ankle.armature=0.002",
      "knee.stiffness=0.5", "knee.damping=0.03",     "knee.armature=0.001",
      "phase.trunk_mass_double_support=3", "phase.trunk_mass_single_support=7"};
  std::vector<std::string> with_friction = rich;
  with_friction.insert(with_friction.end(), {"ankle.coulomb=0.02", "knee.coulomb=0.01"});
  const BipedModel smooth = paperModel(rich), rough = paperModel(with_friction);
  const Eigen::Vector4d e_rough = eigenExtents(rough, 5.0, d.failure.theta1, d.failure.theta2);
  EXPECT_EQ(e_rough, eigenExtents(smooth, 5.0, d.failure.theta1, d.failure.theta2));
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(e_rough[k], 0.081, 0.1 * 0.081) << "mode " << k + 1;
  const TrainConfig r = adaptToModel(d, rough);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(r.axes[k].range, d.axes[k].range) << "mode " << k + 1;

  std::vector<std::string> damped_knee = with_friction;
  damped_knee.push_back("knee.damping=1");
  const BipedModel other = paperModel(damped_knee);
  const TrainConfig o = adaptToModel(d, other);
  const Eigen::Vector4d e = eigenExtents(other, 5.0, d.failure.theta1, d.failure.theta2);
  EXPECT_GT(e[0], 1.8 * 0.081);      // the knee folding
  EXPECT_LT(e[3], 0.15 * 0.081);     // the fast stable mode
  for (int k = 0; k < 4; ++k) {
    const double written = d.axes[k].range / 0.081, adapted = o.axes[k].range / e[k];
    if (std::fabs(e[k] / 0.081 - 1) > 0.1) EXPECT_NEAR(adapted, written, 1e-12 * written) << "mode " << k + 1;
    else EXPECT_EQ(o.axes[k].range, d.axes[k].range) << "mode " << k + 1;
  }
  EXPECT_GT(o.axes[0].range, 1.8 * d.axes[0].range);
  EXPECT_LT(o.axes[3].range, 0.15 * d.axes[3].range);
}

// The lag and delay drawn in training are written as shares of the paper's LQR margins
// at its middle mass (about a half and a third); another robot's follow its own LQR's,
// and a config without them stays without.
TEST(AdaptToModel, TheLagAndDelayRangesFollowLqrsMargins) {
  TrainConfig d = TrainConfig::defaults();
  d.adapt_to_model = true;
  ASSERT_TRUE(d.randomize.lag.active() && d.randomize.delay.active());
  auto margins = [&](const BipedModel& m) {
    const double mid = 0.5 * (m.phase.trunk_mass_double_support + m.phase.trunk_mass_single_support);
    const LinearModel lin = designLinearization(m, mid);
    const auto K = LqrController::design(m, mid, m.control_dt).gain();
    return std::make_pair(lagMargin(lin, K, m.control_dt), delayMargin(lin, K, m.control_dt));
  };
  const auto paper_margins = margins(paperModel());
  EXPECT_NEAR(paper_margins.first, 0.0106, 0.02 * 0.0106);
  EXPECT_NEAR(paper_margins.second, 0.0087, 0.02 * 0.0087);
  const TrainConfig paper = adaptToModel(d, paperModel());
  EXPECT_EQ(paper.randomize.lag.hi, d.randomize.lag.hi);
  EXPECT_EQ(paper.randomize.delay.hi, d.randomize.delay.hi);

  // models/robots/rich_leg.yaml: twice the paper's margins and more.
  const BipedModel rich = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/robots/rich_leg.yaml");
  const auto m = margins(rich);
  EXPECT_GT(m.first, 2 * paper_margins.first);
  EXPECT_GT(m.second, 2 * paper_margins.second);
  const TrainConfig r = adaptToModel(d, rich);
  EXPECT_EQ(r.randomize.lag.lo, 0.0);
  EXPECT_NEAR(r.randomize.lag.hi / m.first, d.randomize.lag.hi / 0.0106, 1e-12);
  EXPECT_NEAR(r.randomize.delay.hi / m.second, d.randomize.delay.hi / 0.0087, 1e-12);
  // Shares the model's LQR survives: under half its lag margin, under 0.4 of its delay margin.
  EXPECT_LT(r.randomize.lag.hi, 0.5 * m.first);
  EXPECT_LT(r.randomize.delay.hi, 0.4 * m.second);

  d.randomize.lag = {};
  d.randomize.delay = {};
  const TrainConfig none = adaptToModel(d, rich);
  EXPECT_FALSE(none.randomize.lag.active());
  EXPECT_FALSE(none.randomize.delay.active());
}

}  // namespace
}  // namespace biped::learn
