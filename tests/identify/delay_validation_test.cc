// An actuation delay: a robot whose ankle acts 10 ms after the logged command. Fitted
// as a parameter it comes out within 1 ms (its interval, ±0.04 ms, is too narrow for
// the ~0.05 ms it is off: docs/identify.md); left out, the residual tests flag the
// model and say that the torque acts later than the model says.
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



class Delayed : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    RecordOptions o;
    o.duration_s = 12;
    o.rate_hz = 200;
    o.excitation.kind = ExcitationKind::kMultisine;
    o.excitation.amplitude = 1.5;
    o.noise = 0.002;
    o.seed = 11;
    o.lqr_mass = 6.25;
    const RecordResult r = record(paper({"ankle.stiffness=2.5", "ankle.damping=0.15", "knee.stiffness=1.0",
                                         "knee.damping=0.03", "ankle.delay=0.01"}),
                                  o);
    log_ = new PreparedLog(asLog(r.measured, paper(), true));
  }
  static void TearDownTestSuite() { delete log_; }
  static PreparedLog* log_;
};
PreparedLog* Delayed::log_ = nullptr;

TEST_F(Delayed, ValidationFlagsTheDelayNotFitted) {
  IdentifyOptions o;
  o.fit = cli::parseFitList("ankle.stiffness,ankle.damping,knee.stiffness,knee.damping");
  const IdentifyResult r = identify(paper(), {*log_}, o);
  ASSERT_TRUE(r.validation.done);
  EXPECT_FALSE(r.validation.passed);
  bool says_delay = false;
  for (const auto& f : r.validation.findings) says_delay = says_delay || f.find("delay") != std::string::npos;
  EXPECT_TRUE(says_delay);
  for (const auto& e : r.estimates) EXPECT_FALSE(e.trustworthy) << e.path;
}

TEST_F(Delayed, FittedDelayWithinOneMillisecondAndValidationPasses) {
  IdentifyOptions o;
  o.fit = cli::parseFitList("ankle.stiffness,ankle.damping,knee.stiffness,knee.damping,ankle.delay");
  const IdentifyResult r = identify(paper(), {*log_}, o);
  ASSERT_EQ(r.estimates.size(), 5u);
  const ParameterEstimate& d = r.estimates[4];
  EXPECT_EQ(d.path, "ankle.delay");
  EXPECT_NEAR(d.value, 0.01, 0.001);
  EXPECT_TRUE(d.identifiable);
  EXPECT_GT(d.std_error, 0.0);
  EXPECT_NEAR(r.estimates[0].value, 2.5, 0.03 * 2.5);
  EXPECT_TRUE(r.validation.passed);
  for (const auto& f : r.validation.findings) ADD_FAILURE() << f;
  EXPECT_EQ(r.calibrated.ankle.delay, d.value);
}

}  // namespace
}  // namespace biped::identify
