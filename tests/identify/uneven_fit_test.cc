// Logs as a robot's logger writes them (NOTES §5, docs/identify.md "Uneven time steps"):
// rows every 4-6 ms from a logger clock of its own, positions only, 20 s, a sprung and
// damped passive knee, LQR + a 1.5 N m multisine. Two seeds of each torque convention
// here; the 20-seed study is calibration/uneven_study.sh.
#include <gtest/gtest.h>

#include <cmath>

#include "biped/identify/identify.h"
#include "biped/identify/recorder.h"
#include "biped/model/model_yaml.h"
#include "identify_test_util.h"

namespace biped::identify {
namespace {

using testing::asLog;
using testing::paper;



void fitAndCheck(uint64_t seed, bool control_at_rows) {
  RecordOptions o;
  o.duration_s = 20;
  o.rate_hz = 200;
  o.log_rate_hz = 200;
  o.log_jitter_s = 0.001;
  o.control_at_rows = control_at_rows;
  o.excitation.kind = ExcitationKind::kMultisine;
  o.excitation.amplitude = 1.5;
  o.noise = 0.002;
  o.seed = seed;
  o.lqr_mass = 6.25;
  const RecordResult rec = record(
      paper({"ankle.stiffness=2.5", "ankle.damping=0.15", "knee.stiffness=1.0", "knee.damping=0.03"}), o);
  const BipedModel prior = paper();
  IdentifyOptions io;
  io.fit = cli::parseFitList("ankle.stiffness,ankle.damping,knee.stiffness,knee.damping");
  const TorqueTiming timing = control_at_rows ? TorqueTiming::kZoh : TorqueTiming::kHeldSampled;
  const IdentifyResult r = identify(prior, {asLog(rec.measured, prior, false, {}, timing, 200)}, io);
  const double truth[4] = {2.5, 0.15, 1.0, 0.03}, tol[4] = {0.03, 0.10, 0.15, 0.15};
  ASSERT_EQ(r.estimates.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    const ParameterEstimate& e = r.estimates[i];
    EXPECT_NEAR(e.value, truth[i], tol[i] * truth[i]) << e.path << " seed " << seed << " rows " << control_at_rows;
    EXPECT_LE(e.lo, truth[i]) << e.path << " seed " << seed;
    EXPECT_GE(e.hi, truth[i]) << e.path << " seed " << seed;
  }
  EXPECT_TRUE(r.output.converged);
  if (!control_at_rows) EXPECT_GT(r.output.free_commands, 50u);  // the commands no row saw, fitted
}

TEST(UnevenSteps, HeldCommandOfA200HzControllerSampledAtTheRows) {
  fitAndCheck(1, false);
  fitAndCheck(2, false);
}

TEST(UnevenSteps, ControllerAtTheUnevenRows) {
  fitAndCheck(1, true);
  fitAndCheck(3, true);
}

}  // namespace
}  // namespace biped::identify
