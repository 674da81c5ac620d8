// biped scenario and biped robustness as a user runs them: the outputs of docs/formats.md, same seed ⇒
// same bytes (on any thread count), one-line errors that leave nothing behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <algorithm>

#include "../cli/cli_test_util.h"
#include "biped/control/lqr.h"
#include "biped/io/json.h"
#include "biped/model/model_yaml.h"
#include "biped/scenario/robustness.h"

namespace biped {
namespace {

// The shared CLI test helpers (tests/cli/cli_test_util.h).
const auto& biped = testing::runBiped;
const auto& tmp = testing::tempDir;
using Ran = testing::RunResult;
using testing::exists;
using testing::slurp;

const std::string kBase =
    "scenario --model models/paper_biped.yaml --controller lqr --scenario models/scenarios/dsp_to_ssp.yaml ";

TEST(ScenarioCli, WritesItsOutputs) {
  const std::string d = tmp("outputs");
  const Ran r = biped(kBase + "--set scenario.duration=2 --out " + d);
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"trajectory.csv", "metrics.json", "phase_theta1.svg", "phase_theta2.svg",
                        "time_series.svg", "scenario.yaml"})
    EXPECT_TRUE(exists(d + "/" + f)) << f;
  const std::string csv = slurp(d + "/trajectory.csv");
  EXPECT_EQ(csv.rfind("time,theta1,theta2,omega1,omega2,tau1,tau2,trunk_mass\n", 0), 0u);  // header first (plain CSV)
  const io::Json m = io::Json::parse(slurp(d + "/metrics.json"), "metrics.json");
  EXPECT_EQ(m.items().front().first, "survived");
  EXPECT_TRUE(m["survived"].boolean());
  for (const char* k : {"time_to_failure", "peak_theta1", "peak_theta2", "rms_theta1", "rms_theta2",
                        "limit_cycle_theta1", "limit_cycle_theta2", "control_effort_rms"})
    EXPECT_TRUE(m.has(k)) << k;
  EXPECT_NE(slurp(d + "/phase_theta1.svg").find("theta1 [rad]"), std::string::npos);
}

TEST(ScenarioCli, SameSeedSameBytesOnAnyThreadCount) {
  const std::string d = tmp("seed");
  const std::string args = kBase + "--plant analytic --set scenario.duration=2 --set "
                                   "scenario.sensor_noise.omega1=0.05 --runs 6 ";
  ASSERT_EQ(biped(args + "--seed 7 --threads 2 --out " + d + "/a").code, 0);
  ASSERT_EQ(biped(args + "--seed 7 --threads 1 --out " + d + "/b").code, 0);
  ASSERT_EQ(biped(args + "--seed 8 --threads 2 --out " + d + "/c").code, 0);
  const std::string a = slurp(d + "/a/metrics.json");
  EXPECT_EQ(a, slurp(d + "/b/metrics.json"));
  EXPECT_EQ(slurp(d + "/a/trajectory.csv"), slurp(d + "/b/trajectory.csv"));
  EXPECT_NE(a, slurp(d + "/c/metrics.json"));
  const io::Json m = io::Json::parse(a, "metrics.json");
  EXPECT_EQ(m["runs"].number(), 6);
  EXPECT_GE(m["survival_rate"].number(), 0.0);
  EXPECT_LE(m["survival_rate"].number(), 1.0);
  EXPECT_EQ(m["per_run"].size(), 6u);
}

TEST(ScenarioCli, BadInputIsOneLineAndWritesNothing) {
  const std::string d = tmp("bad");
  const std::string bad = d + "/bad.yaml";
  std::ofstream(bad) << "name: x\nduration: 2\npushes:\n  - {time: 1, impuls: 0.2}\n";
  const Ran r = biped("scenario --model models/paper_biped.yaml --controller lqr --scenario " + bad +
                      " --out " + d + "/out");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find(bad + ":4"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did you mean 'pushes[0].impulse'"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(exists(d + "/out"));
  const Ran n = biped("scenario --model models/paper_biped.yaml --scenario models/scenarios/dsp_to_ssp.yaml --out " +
                      d + "/out2");
  EXPECT_NE(n.code, 0);
  EXPECT_NE(n.out.find("--policy"), std::string::npos) << n.out;
}

TEST(Robustness, QuickBenchmarkScoresEveryCategory) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  scenario::ScenarioSpec base = scenario::loadScenario(
      std::string(BIPED_SOURCE_DIR) + "/models/scenarios/dsp_to_ssp.yaml", {"duration=3"});
  scenario::RobustnessConfig c;
  c.levels = 3;
  scenario::RunOptions twin;
  twin.plant_kind = PlantKind::kAnalytic;
  const double mass = 0.5 * (m.phase.trunk_mass_double_support + m.phase.trunk_mass_single_support);
  const LqrController lqr = LqrController::design(m, mass, m.control_dt);
  const auto r = scenario::runRobustness(base, m, lqr, "lqr", c, 2, twin);
  ASSERT_EQ(r.scores.size(), 6u);
  for (auto& s : r.scores) EXPECT_GT(s.trials, 0) << s.category;
  // Level 0 of every disturbance is the undisturbed run, which LQR survives; the
  // model category's middle level is the nominal model.
  for (auto& t : r.trials)
    if ((t.category != "model" && t.level == 0) || (t.category == "model" && t.level == 1))
      EXPECT_TRUE(t.survived) << t.category << " " << t.parameter;
  // The largest torque noise (2 N m) and delay (40 ms) defeat it: the benchmark separates.
  for (auto& t : r.trials)
    if ((t.category == "torque_noise" || t.category == "time_delay") && t.level == 2)
      EXPECT_FALSE(t.survived) << t.category;
  EXPECT_EQ(r.skipped_parameters.size(), 8u);  // the paper model's zero parameters

  // Deterministic: the same run again gives the same trials.
  const auto again = scenario::runRobustness(base, m, lqr, "lqr", c, 1, twin);
  ASSERT_EQ(again.trials.size(), r.trials.size());
  for (size_t i = 0; i < r.trials.size(); ++i) {
    EXPECT_EQ(again.trials[i].survived, r.trials[i].survived);
    EXPECT_EQ(again.trials[i].balance_time, r.trials[i].balance_time);
  }
}

TEST(Robustness, CliPrintsTheTableAndWritesIt) {
  const std::string d = tmp("rob");
  const Ran r = biped("robustness --model models/paper_biped.yaml --controller lqr --plant analytic "
                      "--quick --set scenario.duration=2 --out " + d);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| velocity_noise |"), std::string::npos) << r.out;
  for (const char* f : {"robustness.csv", "robustness.md", "robustness.json", "robustness_levels.csv",
                        "robustness.svg", "robustness_levels.svg", "config.yaml"})
    EXPECT_TRUE(exists(d + "/" + f)) << f;
  const std::string csv = slurp(d + "/robustness.csv");
  EXPECT_EQ(csv.rfind("category,controller,successes,trials,score\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  const Ran bad = biped("robustness --model models/paper_biped.yaml --controller lqr --set config.levls=3");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("did you mean 'levels'"), std::string::npos) << bad.out;
}

}  // namespace
}  // namespace biped
