// Do the logs agree: two runs of one robot pass the test, two runs whose ankle damping
// differs are flagged on that term alone, and the new-log interval holds both runs.
#include <gtest/gtest.h>

#include <stdexcept>

#include "biped/identify/identify.h"
#include "biped/identify/log_consistency.h"
#include "identify_test_util.h"

namespace biped::identify {
namespace {

using testing::asLog;
using testing::paper;

const std::vector<std::string> kCommon = {"ankle.stiffness=2.5", "knee.damping=0.03"};

BipedModel robot(double ankle_damping) {
  std::vector<std::string> sets = kCommon;
  sets.push_back("ankle.damping=" + std::to_string(ankle_damping));
  return paper(sets);
}

// Two 10 s logs at 200 Hz with 0.002 rad noise, of robots with these ankle dampings.
IdentifyResult fitTwoRuns(double damping_a, double damping_b) {
  const BipedModel prior = paper(kCommon);
  std::vector<PreparedLog> logs;
  uint64_t seed = 1;
  for (double c : {damping_a, damping_b})
    logs.push_back(asLog(record(robot(c), testing::recording(10, 0.002, seed++)).measured, prior, true));
  IdentifyOptions io;
  io.method = FitMethod::kEquation;
  io.validate_model = false;
  io.fit = cli::parseFitList("ankle.stiffness,ankle.damping,knee.damping");
  return identify(prior, logs, io);
}

const ParameterSpread& spreadOf(const LogConsistency& c, const std::string& path) {
  for (const auto& s : c.params)
    if (s.path == path) return s;
  throw std::runtime_error("no spread of " + path);
}

bool warns(const IdentifyResult& r) {
  for (const auto& w : r.warnings)
    if (w.find("the logs disagree") != std::string::npos) return true;
  return false;
}

TEST(LogConsistency, TwoRunsOfOneRobotAgree) {
  const IdentifyResult r = fitTwoRuns(0.15, 0.15);
  ASSERT_TRUE(r.consistency.done);
  ASSERT_EQ(r.consistency.params.size(), 3u);
  for (const auto& s : r.consistency.params) {
    EXPECT_EQ(s.dof, 1) << s.path;
    EXPECT_TRUE(s.consistent) << s.path << " Q " << s.q << " > " << s.q_limit;
  }
  EXPECT_FALSE(warns(r));
}

TEST(LogConsistency, FlagsTheTermThatDiffersBetweenRunsAndWidensItsInterval) {
  const IdentifyResult r = fitTwoRuns(0.10, 0.25);
  ASSERT_TRUE(r.consistency.done);
  const ParameterSpread& c = spreadOf(r.consistency, "ankle.damping");
  EXPECT_FALSE(c.consistent) << "Q " << c.q;
  EXPECT_NEAR(c.values[0], 0.10, 0.02);
  EXPECT_NEAR(c.values[1], 0.25, 0.02);
  // The joint fit's own interval is too narrow for either run; the new-log one holds both.
  EXPECT_TRUE(r.estimates[1].lo > 0.10 || r.estimates[1].hi < 0.25);
  EXPECT_LT(c.new_log_lo, 0.10);
  EXPECT_GT(c.new_log_hi, 0.25);
  EXPECT_GT(c.between_sd, 0.05);
  EXPECT_TRUE(spreadOf(r.consistency, "ankle.stiffness").consistent);
  EXPECT_TRUE(warns(r));
}

TEST(LogConsistency, OneLogIsNotTested) {
  const BipedModel m = robot(0.15);
  IdentifyOptions io;
  io.method = FitMethod::kEquation;
  io.validate_model = false;
  io.fit = cli::parseFitList("ankle.stiffness,ankle.damping");
  const IdentifyResult r =
      identify(m, {asLog(record(m, testing::recording(10, 0.002, 1)).measured, m, true)}, io);
  EXPECT_FALSE(r.consistency.done);
  EXPECT_FALSE(warns(r));
}

}  // namespace
}  // namespace biped::identify
