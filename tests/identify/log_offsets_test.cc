// Per-log torque offsets (FitOptions::log_offsets): a constant added to a log's torque
// columns leaves the fit unchanged, logs with different offsets fit together like clean
// ones, and the option is refused where it has no meaning.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/core/error.h"
#include "biped/identify/identify.h"
#include "identify_test_util.h"

namespace biped::identify {
namespace {

using testing::paper;

const std::vector<std::string> kTruth = {"ankle.stiffness=2.5", "ankle.damping=0.15", "knee.damping=0.03"};

// A 10 s log of the truth under LQR, with `offset1` N m added to the ankle's torque column.
MotionLog offsetLog(uint64_t seed, double offset1) {
  const RecordResult rec = record(paper(kTruth), testing::recording(10, 0.002, seed));
  MotionLog log = testing::asMotionLog(rec.measured, true);
  for (double& t : log.tau1) t += offset1;
  return log;
}

IdentifyOptions equationFit(bool offsets) {
  IdentifyOptions o;
  o.method = FitMethod::kEquation;
  o.validate_model = false;
  o.fit = {Target::kAnkleStiffness, Target::kAnkleDamping, Target::kKneeDamping};
  o.equation.log_offsets = offsets;
  return o;
}

std::vector<double> fit(const std::vector<MotionLog>& logs, bool offsets) {
  const BipedModel prior = paper();
  std::vector<PreparedLog> prepared;
  for (const auto& l : logs) prepared.push_back(prepareLog(l, prior, DifferentiatorOptions{}));
  return identify(prior, prepared, equationFit(offsets)).final().values;
}

TEST(LogOffsets, AConstantOffsetInALogsTorqueLeavesTheFitUnchanged) {
  const std::vector<double> clean = fit({offsetLog(1, 0.0)}, true);
  const std::vector<double> shifted = fit({offsetLog(1, 0.3)}, true);
  ASSERT_EQ(clean.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(shifted[i], clean[i], 1e-9 * std::fabs(clean[i])) << i;
  // Without the option the same offset moves the fit.
  const std::vector<double> plain = fit({offsetLog(1, 0.3)}, false);
  double moved = 0;
  for (size_t i = 0; i < 3; ++i) moved = std::max(moved, std::fabs(plain[i] - clean[i]) / std::fabs(clean[i]));
  EXPECT_GT(moved, 1e-4);
}

TEST(LogOffsets, LogsWithTheirOwnOffsetsFitTogetherLikeCleanOnesAndNearTheTruth) {
  const std::vector<double> clean = fit({offsetLog(1, 0.0), offsetLog(2, 0.0)}, true);
  const std::vector<double> shifted = fit({offsetLog(1, 0.3), offsetLog(2, -0.2)}, true);
  const double truth[3] = {2.5, 0.15, 0.03};
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(shifted[i], clean[i], 1e-9 * std::fabs(clean[i])) << i;
    EXPECT_NEAR(shifted[i], truth[i], 0.05 * truth[i]) << i;
  }
}

TEST(LogOffsets, RefusedWithOutputError) {
  IdentifyOptions o = equationFit(true);
  o.method = FitMethod::kBoth;
  try {
    o.validate();
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("IdentifyOptions::equation.log_offsets"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace biped::identify
