// Identification on logs written by the recorder: exact recovery from noise-free
// data, the accuracy targets on 30 s / 200 Hz / 0.002 rad logs (with rates,
// positions only, 1 % outliers), unidentifiable parameters flagged instead of given a
// meaningless number.
#include <gtest/gtest.h>

#include <functional>

#include <cmath>

#include "biped/identify/identify.h"
#include "biped/identify/recorder.h"
#include "biped/core/error.h"
#include "biped/model/model_yaml.h"
#include "identify_test_util.h"

namespace biped::identify {
namespace {

using testing::asLog;
using testing::paper;

const std::vector<std::string> kTruth = {"ankle.stiffness=2.5", "ankle.damping=0.15",
                                         "knee.damping=0.03"};


// The accuracy targets' logs: 30 s at 200 Hz, 0.002 rad noise.
RecordOptions mustShowRecording(uint64_t seed) { return testing::recording(30, 0.002, seed); }

void expectWithin3PercentAndCovered(const IdentifyResult& r, const std::string& what) {
  const double truth[3] = {2.5, 0.15, 0.03};
  ASSERT_EQ(r.estimates.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const ParameterEstimate& e = r.estimates[i];
    ASSERT_TRUE(e.identifiable) << what << " " << e.path << ": " << e.note;
    EXPECT_NEAR(e.value, truth[i], 0.03 * truth[i]) << what << " " << e.path;
    EXPECT_LE(e.lo, truth[i]) << what << " " << e.path;
    EXPECT_GE(e.hi, truth[i]) << what << " " << e.path;
    EXPECT_GT(e.std_error, 0.0);
  }
  EXPECT_TRUE(r.final().converged) << what;
}

// A 6 s log of `truth` with noise-free angles and rates, recorded on the analytic plant,
// prepared against `prior`.
std::vector<PreparedLog> noiseFreeLog(const BipedModel& truth, const BipedModel& prior, uint64_t seed) {
  RecordOptions o = mustShowRecording(seed);
  o.duration_s = 6;
  o.noise = 0.0;
  o.velocity_noise = 0.0;
  o.plant = PlantKind::kAnalytic;
  o.plant_options.substep = 2.5e-4;
  return {asLog(record(truth, o).measured, prior, true)};
}

TEST(IdentifyExact, NoiseFreeLogRecoversEveryJointTerm) {
  // Both joints actuated and sprung: both methods must land on the truth.
  BipedModel truth = paper({"ankle.stiffness=2.5", "ankle.damping=0.15", "ankle.coulomb=0.05",
                            "knee.stiffness=1.0", "knee.damping=0.03", "knee.torque_limit=5"});
  const BipedModel prior = paper();
  const std::vector<PreparedLog> logs = noiseFreeLog(truth, prior, 1);
  IdentifyOptions io;
  io.fit = cli::parseFitList("ankle.stiffness,ankle.damping,ankle.coulomb,knee.stiffness,knee.damping");
  const double want[5] = {2.5, 0.15, 0.05, 1.0, 0.03};
  for (std::string method : {"equation", "output"}) {
    io.method = cli::parseFitMethod(method);
    const IdentifyResult r = identify(prior, logs, io);
    for (size_t i = 0; i < 5; ++i)
      EXPECT_NEAR(r.final().values[i], want[i], (method == "output" ? 1e-4 : 1e-3) * (1 + want[i]))
          << method << " " << r.params.params()[i].path;
  }
}

// A motor whose torque constant is off its data sheet: the log's torque column is the
// command, the joint gets 1.2 (ankle) and 0.9 (knee) of it. Equation error finds both
// gains beside the ankle's damping, with either weighting of the two equations.
TEST(IdentifyExact, NoiseFreeLogRecoversTheTorqueGains) {
  BipedModel truth = paper({"ankle.damping=0.15", "knee.damping=0.03", "knee.torque_limit=5",
                            "ankle.torque_gain=1.2", "knee.torque_gain=0.9"});
  const BipedModel prior = paper({"ankle.damping=0.15", "knee.damping=0.03", "knee.torque_limit=5"});
  const std::vector<PreparedLog> logs = noiseFreeLog(truth, prior, 2);
  IdentifyOptions io;
  io.method = FitMethod::kEquation;
  io.fit = cli::parseFitList("ankle.torque_gain,knee.torque_gain,ankle.damping");
  const double want[3] = {1.2, 0.9, 0.15};
  for (bool pooled : {false, true}) {
    io.equation.pooled_weights = pooled;
    const IdentifyResult r = identify(prior, logs, io);
    for (size_t i = 0; i < 3; ++i)
      EXPECT_NEAR(r.final().values[i], want[i], 1e-3 * (1 + want[i]))
          << "pooled " << pooled << " " << r.params.params()[i].path;
  }
}

// Friction that rises over 0.3 rad/s instead of switching at 0.01: equation error finds
// the smoothing width beside the Coulomb level and the damping, started from the prior's.
TEST(IdentifyExact, NoiseFreeLogRecoversTheFrictionsSmoothingWidth) {
  const std::vector<std::string> common = {"ankle.damping=0.15", "ankle.coulomb=0.2", "knee.damping=0.03"};
  std::vector<std::string> wide = common;
  wide.push_back("ankle.coulomb_velocity=0.3");
  const BipedModel truth = paper(wide), prior = paper(common);
  const std::vector<PreparedLog> logs = noiseFreeLog(truth, prior, 3);
  IdentifyOptions io;
  io.method = FitMethod::kEquation;
  io.fit = cli::parseFitList("ankle.coulomb_velocity,ankle.coulomb,ankle.damping");
  const IdentifyResult r = identify(prior, logs, io);
  const double want[3] = {0.3, 0.2, 0.15};
  for (size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(r.final().values[i], want[i], 1e-3 * (1 + want[i])) << r.params.params()[i].path;
}

class MustShow : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    clean_ = new RecordResult(record(paper(kTruth), mustShowRecording(1)));
    RecordOptions o = mustShowRecording(1);
    o.outlier_fraction = 0.01;
    glitchy_ = new RecordResult(record(paper(kTruth), o));
  }
  static void TearDownTestSuite() {
    delete clean_;
    delete glitchy_;
  }
  static IdentifyResult fit(const Trajectory& tr, bool rates) {
    IdentifyOptions io;
    io.fit = cli::parseFitList("ankle.stiffness,ankle.damping,knee.damping");
    const BipedModel prior = paper();
    return identify(prior, {asLog(tr, prior, rates)}, io);
  }
  static RecordResult* clean_;
  static RecordResult* glitchy_;
};
RecordResult* MustShow::clean_ = nullptr;
RecordResult* MustShow::glitchy_ = nullptr;

TEST_F(MustShow, ThirtySecondLogWithRates) {
  EXPECT_LT(clean_->max_theta[0], 0.2);  // balanced throughout
  expectWithin3PercentAndCovered(fit(clean_->measured, true), "with rates");
}

TEST_F(MustShow, PositionsOnly) {
  expectWithin3PercentAndCovered(fit(clean_->measured, false), "positions only");
}

TEST_F(MustShow, OnePercentOutliers) {
  EXPECT_EQ(glitchy_->outliers, 60u);
  const IdentifyResult r = fit(glitchy_->measured, true);
  expectWithin3PercentAndCovered(r, "1 % outliers");
  // Without rejecting them, the equation-error start is visibly worse: its largest
  // relative error at least doubles.
  IdentifyOptions io;
  io.fit = cli::parseFitList("ankle.stiffness,ankle.damping,knee.damping");
  io.method = FitMethod::kEquation;
  io.validate_model = false;
  const BipedModel prior = paper();
  DifferentiatorOptions keep_all;
  keep_all.outlier_z = 0;
  const IdentifyResult with = identify(prior, {asLog(glitchy_->measured, prior, true)}, io);
  const IdentifyResult without = identify(prior, {asLog(glitchy_->measured, prior, true, keep_all)}, io);
  const double truth[3] = {2.5, 0.15, 0.03};
  double worst_with = 0, worst_without = 0;
  for (int i = 0; i < 3; ++i) {
    worst_with = std::max(worst_with, std::fabs(with.final().values[i] / truth[i] - 1));
    worst_without = std::max(worst_without, std::fabs(without.final().values[i] / truth[i] - 1));
  }
  EXPECT_GT(worst_without, 2 * worst_with) << worst_with << " vs " << worst_without;
}

TEST_F(MustShow, OutlierRowsAreFoundByTheDifferentiator) {
  const PreparedLog p = asLog(glitchy_->measured, paper(), true);
  EXPECT_GE(p.smooth.outliers, 57u);  // a glitch can be small enough to pass as noise
  EXPECT_LE(p.smooth.outliers, 66u);
}

TEST(IdentifyFlags, PaperStiffnessIsWeaklyDeterminedAndKeepsItsInterval) {
  // The paper's k = 0.01 N m/rad beside 17.7 N m/rad of gravity stiffness: the fit
  // must flag it, and still give its standard error and interval (docs/formats.md).
  const BipedModel m = paper();
  RecordOptions o = mustShowRecording(2);
  o.duration_s = 15;
  const RecordResult rec = record(m, o);
  IdentifyOptions io;
  io.fit = cli::parseFitList("ankle.stiffness,ankle.damping");
  const IdentifyResult r = identify(m, {asLog(rec.measured, m, true)}, io);
  ASSERT_EQ(r.estimates.size(), 2u);
  const ParameterEstimate& k = r.estimates[0];
  EXPECT_TRUE(k.weakly_determined) << k.note;
  EXPECT_TRUE(k.identifiable);
  EXPECT_GT(k.std_error, 0.0);
  EXPECT_LT(k.lo, k.value);
  EXPECT_GT(k.hi, k.value);
  EXPECT_FALSE(r.warnings.empty());
  ASSERT_EQ(r.covariance_paths.size(), 2u);  // both have an interval, so both are in the block
}

TEST(IdentifyFlags, InseparableParametersKeepThePriorAndTheRestIsRefitted) {
  // The shank's inertia and the ankle's rotor inertia enter the equations only as their
  // sum (both add to the ankle's M11): no log can separate them.
  const BipedModel truth = paper(kTruth);
  RecordOptions o = mustShowRecording(3);
  o.duration_s = 10;
  const RecordResult rec = record(truth, o);
  const BipedModel prior = paper(kTruth);
  IdentifyOptions io;
  io.fit = cli::parseFitList("ankle.damping,shank.inertia,ankle.armature");
  io.method = FitMethod::kEquation;
  const IdentifyResult r = identify(prior, {asLog(rec.measured, prior, true)}, io);
  ASSERT_EQ(r.estimates.size(), 3u);
  EXPECT_TRUE(r.estimates[0].identifiable) << r.estimates[0].note;
  EXPECT_NEAR(r.estimates[0].value, 0.15, 0.02);
  for (size_t i = 1; i < 3; ++i) {
    EXPECT_FALSE(r.estimates[i].identifiable) << r.estimates[i].path;
    EXPECT_TRUE(r.estimates[i].structural) << r.estimates[i].path << ": " << r.estimates[i].note;
    EXPECT_EQ(r.estimates[i].value, r.prior_values[i]);
  }
  EXPECT_EQ(r.calibrated.shank.inertia, prior.shank.inertia);
  EXPECT_EQ(r.calibrated.ankle.armature, prior.ankle.armature);
  EXPECT_EQ(r.calibrated.ankle.damping, r.estimates[0].value);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(IdentifyFlags, RejectsUnknownFitPaths) {
  // The command line's parser names the flag.
  EXPECT_NE(errorOf([] { cli::parseFitList("ankle.stifness"); }).find("--fit 'ankle.stifness'"), std::string::npos);
  EXPECT_THROW(cli::parseFitList("gravity"), InputError);
  EXPECT_NE(errorOf([] { cli::parseFitList("ankle.damping,ankle.damping"); }).find("--fit 'ankle.damping': listed twice"),
            std::string::npos);
  EXPECT_EQ(cli::parseFitList("ankle.damping, knee.coulomb").size(), 2u);
  // The library names the field.
  EXPECT_EQ(errorOf([] { ParameterSet::of({Target::kAnkleDamping, Target::kAnkleDamping}); }),
            "IdentifyOptions::fit: ankle.damping listed twice");
  EXPECT_EQ(errorOf([] { ParameterSet::of({}); }), "IdentifyOptions::fit: no parameters given");
  EXPECT_EQ(ParameterSet::of({Target::kAnkleDamping, Target::kKneeCoulomb}).size(), 2u);
}

TEST(IdentifyFlags, LibraryErrorsNameFieldsAndTheCommandLineNamesFlags) {
  IdentifyOptions io;
  io.output.segment_s = 0;
  const std::string seg = errorOf([&] { io.validate(); });
  EXPECT_EQ(seg, "IdentifyOptions::output.segment_s must be > 0 s");
  EXPECT_EQ(cli::flagMessage(seg), "--segment must be > 0 s");
  io = IdentifyOptions();
  io.equation.huber = -1;
  EXPECT_EQ(cli::flagMessage(errorOf([&] { io.validate(); })), "--huber must be > 0");
  RecordOptions ro;
  ro.lqr_mass = 8.5;
  ro.duration_s = 0;
  const std::string dur = errorOf([&] { ro.validate(); });
  EXPECT_EQ(dur, "RecordOptions::duration_s must be > 0 s");
  EXPECT_EQ(cli::flagMessage(dur), "--duration must be > 0 s");
  ro.duration_s = 1;
  ro.log_rate_hz = 190;
  ro.log_jitter_s = 0.01;
  EXPECT_EQ(cli::flagMessage(errorOf([&] { ro.validate(); })).rfind("--log-jitter must be in [0, half", 0), 0u);
  ExcitationOptions eo;
  eo.amplitude = -1;
  const std::string amp = errorOf([&] { Excitation(eo, 1.0); });
  EXPECT_EQ(amp, "ExcitationOptions::amplitude must be >= 0 N m");
  EXPECT_EQ(cli::flagMessage(amp), "--amplitude must be >= 0 N m");
  EXPECT_EQ(cli::parseFitMethod("output"), FitMethod::kOutput);
  EXPECT_THROW(cli::parseFitMethod("outputs"), InputError);
}


TEST(IdentifyFlags, AnOutputErrorStoppedAtItsCapSaysHowFarTheValuesStillMoved) {
  // Output error cut off after 3 iterations from the prior: the warning gives the move of
  // the last iterations in standard errors, from the trail of the solve, and the fit is
  // not called converged.
  const BipedModel truth = paper(kTruth), prior = paper();
  RecordOptions o = mustShowRecording(3);
  o.duration_s = 6;
  const RecordResult rec = record(truth, o);
  IdentifyOptions io;
  io.fit = cli::parseFitList("ankle.stiffness,ankle.damping,knee.damping");
  io.method = FitMethod::kOutput;
  io.validate_model = false;
  io.output.max_iterations = 3;
  const IdentifyResult r = identify(prior, {asLog(rec.measured, prior, true)}, io);
  const FitResult& f = r.final();
  ASSERT_FALSE(f.converged);
  ASSERT_GT(f.creep_iterations, 0);
  ASSERT_EQ(f.creep_values.size(), 3u);
  bool said = false;
  for (const auto& w : r.warnings)
    said = said || (w.find("did not converge") != std::string::npos &&
                    w.find("standard errors") != std::string::npos);
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace biped::identify
