// The scenario output layer: a batch's means are finite when a run ended in a
// simulation failure, and the limit cycle is averaged over the survivors only (the
// definition evaluate uses).
#include "biped/report/scenario_output.h"

#include <gtest/gtest.h>

#include <cmath>

namespace biped::report {
namespace {

scenario::RunResult run(bool survived, double lc, double balance) {
  scenario::RunResult r;
  r.metrics.survived = survived;
  r.metrics.balance_time = balance;
  r.metrics.peak_theta1 = 0.05;
  r.metrics.peak_theta2 = 0.02;
  r.metrics.limit_cycle_theta1 = survived ? lc : NAN;
  r.metrics.limit_cycle_theta2 = survived ? lc / 2 : NAN;
  if (!survived) {
    r.metrics.failure = "simulation: state became non-finite";
    r.metrics.time_to_failure = balance;
  }
  return r;
}

TEST(ScenarioOutput, BatchMeansAreFiniteAndLimitCycleIsOverSurvivors) {
  const std::vector<scenario::RunResult> runs = {run(true, 0.004, 5.0), run(false, 0, 1.0),
                                                  run(true, 0.002, 5.0)};
  const io::Json j = batchJson(runs, 7);
  EXPECT_DOUBLE_EQ(j["survival_rate"].number(), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(j["mean_balance_time"].number(), 11.0 / 3.0);
  EXPECT_DOUBLE_EQ(j["mean_limit_cycle_theta1"].number(), 0.003);
  EXPECT_DOUBLE_EQ(j["mean_limit_cycle_theta2"].number(), 0.0015);
  EXPECT_DOUBLE_EQ(j["mean_peak_theta1"].number(), 0.05);
  // None survived: the limit-cycle mean is null, the others stay numbers.
  const io::Json none = io::Json::parse(batchJson({run(false, 0, 1.0)}, 7).dump(), "metrics.json");
  EXPECT_TRUE(none["mean_limit_cycle_theta1"].isNull());
  EXPECT_TRUE(none["mean_balance_time"].isNumber());
}

}  // namespace
}  // namespace biped::report
