// chooseSettings: leave-one-log-out inside the fit logs, on any number of logs and
// threads.
#include "biped/identify/settings.h"

#include <gtest/gtest.h>

#include "biped/identify/recorder.h"
#include "biped/core/error.h"
#include "identify_test_util.h"

namespace biped::identify {
namespace {

using testing::asMotionLog;
using testing::paper;

// Three 8 s logs of a robot with a stiff, damped ankle (seeds 1-3, 200 Hz, noisy).
std::vector<MotionLog> threeLogs(const BipedModel& truth) {
  std::vector<MotionLog> logs;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    RecordOptions o;
    o.duration_s = 8;
    o.rate_hz = 200;
    o.noise = 0.002;
    o.seed = seed;
    o.lqr_mass = 6.25;
    o.plant = PlantKind::kAnalytic;
    logs.push_back(asMotionLog(record(truth, o).measured, true));
  }
  return logs;
}

std::vector<SettingsCandidate> twoFitSets() {
  const auto damping = cli::parseFitList("ankle.damping");
  const auto both = cli::parseFitList("ankle.stiffness,ankle.damping");
  return {{0.05, 0.1, damping}, {0.05, 0.1, both}, {0.03, 0.05, both}};
}

// The truth has an ankle spring of 2.5 N m/rad where the prior has 0.01: a fit without
// the stiffness cannot predict a log it was not fitted on. Its logs are recorded once.
class Settings : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    logs_ = new std::vector<MotionLog>(threeLogs(paper({"ankle.stiffness=2.5", "ankle.damping=0.15"})));
  }
  static void TearDownTestSuite() {
    delete logs_;
    logs_ = nullptr;
  }
  static IdentifyOptions equationError() {
    IdentifyOptions o;
    o.method = FitMethod::kEquation;
    return o;
  }
  static std::vector<MotionLog>* logs_;
};
std::vector<MotionLog>* Settings::logs_ = nullptr;

TEST_F(Settings, TheFitSetThatHoldsTheTruthWinsHeldOut) {
  const std::vector<MotionLog>& logs = *logs_;
  const SettingsChoice c = chooseSettings(paper(), logs, equationError(), twoFitSets(), Scorer::kBoth, 1);
  ASSERT_EQ(c.trials.size(), 3u);
  for (const auto& t : c.trials) {
    EXPECT_EQ(t.biped.size(), logs.size());  // one fold per log left out
    EXPECT_EQ(t.dfki.size(), logs.size());
  }
  EXPECT_EQ(c.best.fit.size(), 2u);
  EXPECT_LT(c.trials[1].score, c.trials[0].score);
  EXPECT_LT(c.trials[1].score, 1.0);  // better than the prior on the logs left out
}

TEST_F(Settings, TheChoiceIsTheSameOnAnyNumberOfThreads) {
  const std::vector<MotionLog>& logs = *logs_;
  const SettingsChoice one = chooseSettings(paper(), logs, equationError(), twoFitSets(), Scorer::kBoth, 1);
  const SettingsChoice two = chooseSettings(paper(), logs, equationError(), twoFitSets(), Scorer::kBoth, 2);
  ASSERT_EQ(one.trials.size(), two.trials.size());
  for (size_t i = 0; i < one.trials.size(); ++i) {
    EXPECT_EQ(one.trials[i].score, two.trials[i].score) << i;
    for (size_t k = 0; k < logs.size(); ++k) EXPECT_EQ(one.trials[i].dfki[k].pooled, two.trials[i].dfki[k].pooled);
  }
  EXPECT_EQ(one.best.window_s, two.best.window_s);
  EXPECT_EQ(one.best.filter_s, two.best.filter_s);
}

// The prior on the ankle spring (0.01 N m/rad in the prior, 2.5 in the truth) held tight
// or left loose: the cross-validation prefers the loose one, and a set without the spring
// is tried once whatever the prior lists say.
TEST_F(Settings, ThePriorsWidthIsChosenAmongTheCandidates) {
  const auto damping = cli::parseFitList("ankle.damping");
  const auto both = cli::parseFitList("ankle.stiffness,ankle.damping");
  const auto tight = cli::parsePriorSigmas("ankle.stiffness=0.001"), loose = cli::parsePriorSigmas("ankle.stiffness=1000");
  CandidateGrid g;
  g.fits = {damping, both};
  g.priors = {tight, loose};
  const auto grid = gridCandidates(g);
  ASSERT_EQ(grid.size(), 27u);  // 9 windows x filters for the damping, 18 for the pair
  EXPECT_EQ(relativePriorSigmas(both, tight), (std::vector<double>{0.001, 0.0}));
  EXPECT_EQ(relativePriorSigmas(damping, loose), (std::vector<double>{0.0}));
  std::vector<SettingsCandidate> pair = {{0.05, 0.1, both, false, tight}, {0.05, 0.1, both, false, loose}};
  const SettingsChoice c = chooseSettings(paper(), *logs_, equationError(), pair, Scorer::kBoth, 2);
  EXPECT_LT(c.trials[1].score, c.trials[0].score);
  ASSERT_EQ(c.best.prior_sigma.size(), 1u);
  EXPECT_EQ(c.best.prior_sigma[0].rel, 1000.0);
}

TEST(CandidateGrid, EveryAxisMultipliesTheCandidates) {
  CandidateGrid g;
  g.fits = {cli::parseFitList("ankle.damping")};
  g.windows = {0.02, 0.04};
  g.filters = {0.0, 0.1, 0.2};
  g.pooled_weights = {false, true};
  g.log_offsets = {false, true};
  const auto c = gridCandidates(g);
  ASSERT_EQ(c.size(), 24u);
  int pooled = 0, offsets = 0;
  for (const auto& x : c) pooled += x.pooled_weights, offsets += x.log_offsets;
  EXPECT_EQ(pooled, 12);
  EXPECT_EQ(offsets, 12);
  EXPECT_EQ(c.front().window_s, 0.02);
  EXPECT_EQ(c.back().filter_s, 0.2);
}

TEST_F(Settings, OneLogOrNoCandidateIsRefused) {
  const std::vector<MotionLog>& logs = *logs_;
  const IdentifyOptions base = equationError();
  EXPECT_THROW(chooseSettings(paper(), {logs[0]}, base, twoFitSets(), Scorer::kBoth), InputError);
  EXPECT_THROW(chooseSettings(paper(), logs, base, {}, Scorer::kBoth), InputError);
  EXPECT_THROW(chooseSettings(paper(), logs, base, twoFitSets(), Scorer::kBoth, 0), InputError);
}

}  // namespace
}  // namespace biped::identify
