// Physics and bookkeeping checks of the scenario runner: a push changes the angular
// momentum about the ankle by exactly its moment impulse, torque pulses and delays
// land where they should, noise has the σ asked for, a mismatch changes the plant
// only, and LQR survives the shipped double → single support transition.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "biped/control/lqr.h"
#include "biped/model/model_yaml.h"
#include "biped/scenario/runner.h"
#include "biped/scenario/scenario_spec.h"

namespace biped::scenario {
namespace {

BipedModel paper(std::vector<std::string> sets = {}) {
  return loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml", sets);
}

// Zero gravity, no joint springs or dampers: only the push and the motor act on the leg.
BipedModel freeLeg() {
  return paper({"gravity=0", "ankle.stiffness=0", "ankle.damping=0"});
}

// Angular momentum about the ankle O (y axis, positive toward +θ) of the point masses
// at the knee and at the body: L = Σ m (z ẋ − x ż). The paper model has no inertias
// and its shank's mass sits at the knee.
double angularMomentum(const BipedModel& m, const State4& x, double trunk_mass) {
  const double l1 = m.shank.length, c2 = m.trunk.com;
  const double x1 = l1 * std::sin(x[0]), z1 = l1 * std::cos(x[0]);
  const double vx1 = l1 * std::cos(x[0]) * x[2], vz1 = -l1 * std::sin(x[0]) * x[2];
  const double xb = x1 + c2 * std::sin(x[1]), zb = z1 + c2 * std::cos(x[1]);
  const double vxb = vx1 + c2 * std::cos(x[1]) * x[3], vzb = vz1 - c2 * std::sin(x[1]) * x[3];
  return m.shank.mass * (z1 * vx1 - x1 * vz1) + trunk_mass * (zb * vxb - xb * vzb);
}

// Commands a fixed torque sequence (one value per control step) and records what it saw.
class Scripted final : public Controller {
 public:
  explicit Scripted(std::function<double(int)> f) : f_(std::move(f)) {}
  Torque2 act(const Observation& o) override {
    seen.push_back(o);
    return Torque2(f_(static_cast<int>(seen.size()) - 1), 0.0);
  }
  void reset() override { seen.clear(); }
  std::string name() const override { return "scripted"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<Scripted>(f_); }
  std::vector<Observation> seen;

 private:
  std::function<double(int)> f_;
};

const char* kFree = R"(
name: free
duration: 0.12
phase: {schedule: constant}
failure: {theta1: 3, theta2: 3}
)";

TEST(ScenarioPhysics, PushChangesAngularMomentumByItsMomentImpulse) {
  const BipedModel m = freeLeg();
  // 10 N for 50 ms starting mid-step (at 13 ms): the runner must cut the steps there.
  const ScenarioSpec s =
      parseScenario(std::string(kFree) + "pushes:\n  - {time: 0.013, duration: 0.05, force: 10}\n", "p.yaml");
  for (PlantKind kind : {PlantKind::kSimbody, PlantKind::kAnalytic}) {
    ZeroController none;
    RunOptions opt;
    opt.plant_kind = kind;
    opt.plant_options.accuracy = 1e-9;
    opt.plant_options.substep = 1e-4;
    const RunResult r = runScenario(s, m, m, none, 1, false, opt);
    ASSERT_TRUE(r.metrics.survived);
    // Expected: ∫ F z_b dt over the push, z_b from the recorded motion (nearly 0.4 m).
    double expected = 0.0;
    for (size_t i = 0; i + 1 < r.trajectory.samples.size(); ++i) {
      const auto& a = r.trajectory.samples[i];
      const double t0 = std::max(a.t, 0.013), t1 = std::min(a.t + 0.02, 0.063);
      if (t1 <= t0) continue;
      const double zb = m.shank.length * std::cos(a.x[0]) + m.trunk.com * std::cos(a.x[1]);
      expected += 10.0 * zb * (t1 - t0);
    }
    const auto& last = r.trajectory.samples.back();
    const double L = angularMomentum(m, last.x, 8.5);
    EXPECT_NEAR(expected, 10.0 * 0.05 * 0.4, 2e-3);  // the lever arm barely changes
    EXPECT_NEAR(L, expected, 2e-4 * std::fabs(expected)) << plantKindName(kind);
    // Without the push nothing moves.
    const RunResult quiet = runScenario(parseScenario(kFree, "q.yaml"), m, m, none, 1, false, opt);
    EXPECT_NEAR(angularMomentum(m, quiet.trajectory.samples.back().x, 8.5), 0.0, 1e-12) << plantKindName(kind);
  }
}

TEST(ScenarioPhysics, TorquePulseAddsItsImpulseAtTheAnkle) {
  const BipedModel m = freeLeg();
  // 2 N m for 30 ms from 5 ms: the ankle motor is the only external moment about O.
  const ScenarioSpec s = parseScenario(
      std::string(kFree) + "pushes:\n  - {time: 0.005, duration: 0.03, torque: [2.0, 0]}\n", "t.yaml");
  ZeroController none;
  RunOptions opt;
  opt.plant_kind = PlantKind::kAnalytic;
  opt.plant_options.substep = 1e-4;
  const RunResult r = runScenario(s, m, m, none, 1, false, opt);
  EXPECT_NEAR(angularMomentum(m, r.trajectory.samples.back().x, 8.5), 2.0 * 0.03, 1e-6);
  // The recorded (step-average) torque integrates to the same impulse.
  double impulse = 0;
  for (const auto& smp : r.trajectory.samples) impulse += smp.tau[0] * 0.02;
  EXPECT_NEAR(impulse, 0.06, 1e-12);
}

TEST(ScenarioPhysics, DelayShiftsTheCommandAndLagFiltersIt) {
  const BipedModel m = freeLeg();
  RunOptions opt;
  opt.plant_kind = PlantKind::kAnalytic;
  auto cmd = [](int k) { return 0.1 * (k + 1); };
  {  // two whole steps
    Scripted c(cmd);
    const RunResult r = runScenario(parseScenario(std::string(kFree) + "actuation: {delay_steps: 2}\n", "d"),
                                    m, m, c, 1, false, opt);
    const auto& sm = r.trajectory.samples;
    ASSERT_GE(sm.size(), 6u);
    EXPECT_DOUBLE_EQ(sm[0].tau[0], 0.0);
    EXPECT_DOUBLE_EQ(sm[1].tau[0], 0.0);
    for (int k = 2; k < 6; ++k) EXPECT_NEAR(sm[k].tau[0], cmd(k - 2), 1e-12) << k;
  }
  {  // half a step: each step is half the previous command and half the one before
    Scripted c(cmd);
    const RunResult r = runScenario(parseScenario(std::string(kFree) + "actuation: {delay: 0.01}\n", "d"),
                                    m, m, c, 1, false, opt);
    const auto& sm = r.trajectory.samples;
    EXPECT_NEAR(sm[0].tau[0], 0.5 * cmd(0), 1e-12);
    for (int k = 1; k < 5; ++k) EXPECT_NEAR(sm[k].tau[0], 0.5 * (cmd(k - 1) + cmd(k)), 1e-12) << k;
  }
  {  // first-order lag, T = 50 ms, of a 1 N m step: mean over step k is exact
    Scripted c([](int) { return 1.0; });
    const double T = 0.05, dt = 0.02;
    const RunResult r = runScenario(parseScenario(std::string(kFree) + "actuation: {lag: 0.05}\n", "l"),
                                    m, m, c, 1, false, opt);
    const auto& sm = r.trajectory.samples;
    for (int k = 0; k < 5; ++k) {
      const double mean = 1.0 - (T / dt) * (std::exp(-k * dt / T) - std::exp(-(k + 1) * dt / T));
      EXPECT_NEAR(sm[k].tau[0], mean, 1e-12) << k;
    }
  }
}

TEST(ScenarioPhysics, SensorNoiseHasTheAskedSigmaAndDependsOnlyOnTheSeed) {
  const BipedModel m = freeLeg();
  const ScenarioSpec s = parseScenario(
      "duration: 40\nphase: {schedule: constant}\nsensor_noise: {theta1: 0.002, omega2: 0.05}\n", "n.yaml");
  RunOptions opt;
  opt.plant_kind = PlantKind::kAnalytic;
  Scripted c([](int) { return 0.0; });
  runScenario(s, m, m, c, 42, false, opt);
  ASSERT_EQ(c.seen.size(), 2000u);
  auto stats = [&](int ch) {
    double sum = 0, sq = 0;
    for (auto& o : c.seen) { sum += o.x[ch]; sq += o.x[ch] * o.x[ch]; }
    const double mean = sum / c.seen.size();
    return std::make_pair(mean, std::sqrt(sq / c.seen.size() - mean * mean));
  };
  EXPECT_NEAR(stats(0).second, 0.002, 0.002 * 0.05);
  EXPECT_NEAR(stats(3).second, 0.05, 0.05 * 0.05);
  EXPECT_NEAR(stats(0).first, 0.0, 0.0002);
  EXPECT_EQ(stats(1).second, 0.0);  // channels without noise are exact
  const double first = c.seen[7].x[0];
  runScenario(s, m, m, c, 42, false, opt);
  EXPECT_EQ(c.seen[7].x[0], first);
  runScenario(s, m, m, c, 43, false, opt);
  EXPECT_NE(c.seen[7].x[0], first);
}

TEST(ScenarioPhysics, MismatchChangesThePlantOnly) {
  const BipedModel nominal = paper();
  const BipedModel before = nominal;
  const ScenarioSpec s = parseScenario(R"(
duration: 1
initial: [0.02, -0.01, 0, 0]
phase: {schedule: constant}
mismatch:
  - {field: ankle.damping, scale: 4}
  - {field: trunk.com, value: 0.22}
  - {field: phase.trunk_mass_single_support, scale: 1.2}
)",
                                       "mm.yaml");
  const BipedModel plant = s.plantModel(nominal);
  EXPECT_EQ(differingFields(plant, nominal),
            (std::vector<std::string>{"trunk.com", "ankle.damping", "phase.trunk_mass_single_support"}));
  EXPECT_DOUBLE_EQ(plant.ankle.damping, 4 * nominal.ankle.damping);
  EXPECT_DOUBLE_EQ(plant.trunk.com, 0.22);
  EXPECT_TRUE(differingFields(nominal, before).empty());

  // The controller is told the nominal mass; the plant carries the mismatched one.
  LqrController lqr = LqrController::design(nominal, 6.25, 0.02);
  struct Spy final : Controller {
    LqrController* inner;
    std::vector<double> told;
    Torque2 act(const Observation& o) override { told.push_back(o.trunk_mass); return inner->act(o); }
    std::string name() const override { return "spy"; }
    std::unique_ptr<Controller> clone() const override { return std::make_unique<Spy>(*this); }
  } spy;
  spy.inner = &lqr;
  RunOptions opt;
  opt.plant_kind = PlantKind::kAnalytic;
  const RunResult r = runScenario(s, nominal, nominal, spy, 1, false, opt);
  ASSERT_FALSE(spy.told.empty());
  EXPECT_DOUBLE_EQ(spy.told.front(), 8.5);
  EXPECT_DOUBLE_EQ(r.trajectory.samples.front().trunk_mass, 8.5 * 1.2);
  // And the motion differs from the same run without mismatch.
  ScenarioSpec clean = s;
  clean.mismatch.clear();
  const RunResult c = runScenario(clean, nominal, nominal, lqr, 1, false, opt);
  EXPECT_GT(std::fabs(c.trajectory.samples[10].x[0] - r.trajectory.samples[10].x[0]), 1e-6);
}

TEST(ScenarioPhysics, LqrSurvivesDoubleToSingleSupport) {
  const BipedModel m = paper();
  const ScenarioSpec s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/models/scenarios/dsp_to_ssp.yaml",
                                      {"duration=2.5"});
  LqrController lqr = LqrController::design(m, 6.25, m.control_dt);
  const RunResult r = runScenario(s, m, m, lqr, 1, false, {});  // Simbody
  EXPECT_TRUE(r.metrics.survived) << r.metrics.failure;
  EXPECT_LT(r.metrics.peak_theta2, s.bounds.theta2);
  EXPECT_DOUBLE_EQ(r.trajectory.samples.back().trunk_mass, 8.5);
  // Randomized starts, on the twin: all ten survive; a different batch seed moves the starts.
  RunOptions twin;
  twin.plant_kind = PlantKind::kAnalytic;
  const auto runs = runBatch(s, m, m, lqr, 10, 3, 2, twin);
  for (auto& run : runs) EXPECT_TRUE(run.metrics.survived);
  const auto other = runBatch(s, m, m, lqr, 1, 4, 1, twin);
  EXPECT_NE(other[0].metrics.initial[0], runs[0].metrics.initial[0]);
}

// Commands a finite torque, then NaN from step `at` on (a broken controller).
class BreaksAt final : public Controller {
 public:
  explicit BreaksAt(int at) : at_(at) {}
  Torque2 act(const Observation&) override { return Torque2(k_++ < at_ ? 0.1 : NAN, 0.0); }
  void reset() override { k_ = 0; }
  std::string name() const override { return "breaks"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<BreaksAt>(at_); }

 private:
  int at_, k_ = 0;
};

TEST(ScenarioPhysics, ASimulationFailureEndsTheRunWithoutANonFiniteRow) {
  const BipedModel m = paper();
  const ScenarioSpec s = parseScenario("name: t\nduration: 1.0\nphase: {schedule: constant}\n", "t.yaml");
  RunOptions twin;
  twin.plant_kind = PlantKind::kAnalytic;
  BreaksAt ctl(5);
  const RunResult r = runScenario(s, m, m, ctl, 1, false, twin);
  EXPECT_FALSE(r.metrics.survived);
  EXPECT_EQ(r.metrics.failure.rfind("simulation", 0), 0u) << r.metrics.failure;
  ASSERT_EQ(r.trajectory.samples.size(), 6u);  // the five good steps and the one that failed
  for (const auto& row : r.trajectory.samples) EXPECT_TRUE(row.x.allFinite());
  EXPECT_NEAR(r.metrics.balance_time, 6 * m.control_dt, 1e-12);  // failed during step 6
  EXPECT_NEAR(*r.metrics.time_to_failure, r.metrics.balance_time, 1e-12);
  EXPECT_TRUE(std::isfinite(r.metrics.peak_theta1) && std::isfinite(r.metrics.rms_theta1));
  EXPECT_TRUE(std::isnan(r.metrics.limit_cycle_theta1));  // a fallen run has no limit cycle
}

TEST(ScenarioPhysics, WithoutControlTheLegFalls) {
  const BipedModel m = paper();
  const ScenarioSpec s = loadScenario(std::string(BIPED_SOURCE_DIR) + "/models/scenarios/dsp_to_ssp.yaml");
  ZeroController none;
  RunOptions twin;
  twin.plant_kind = PlantKind::kAnalytic;
  const RunResult r = runScenario(s, m, m, none, 1, false, twin);
  EXPECT_FALSE(r.metrics.survived);
  ASSERT_TRUE(r.metrics.time_to_failure.has_value());
  EXPECT_LT(*r.metrics.time_to_failure, 1.0);
  EXPECT_EQ(r.trajectory.samples.back().t, *r.metrics.time_to_failure);
}

}  // namespace
}  // namespace biped::scenario
