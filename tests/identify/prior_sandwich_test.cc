// Priors centred on the model (--prior-sigma) and the sandwich covariance: a prior pulls
// a weakly determined parameter toward the model and its posterior sigma is below the
// prior's; the sandwich equals the white-residual covariance for white residuals and is
// wider for correlated ones; a bad --prior-sigma entry is a one-line error naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "biped/identify/identify.h"
#include "biped/identify/recorder.h"
#include "identify/covariance.h"
#include "biped/core/error.h"
#include "biped/core/random.h"
#include "identify_test_util.h"

namespace biped::identify {
namespace {

using testing::asLog;
using testing::paper;

// y = a + b·x + e, one residual block per row.
struct Line {
  double x, y;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    r[0] = T(y) - (p[0] + p[1] * T(x));
    return true;
  }
};

// Standard errors of (a, b) fitted to `e` as the noise, plain and sandwich (`lag`
// Bartlett lags over one-row clusters).
std::pair<Uncertainty, Uncertainty> lineFit(const std::vector<double>& e, int lag) {
  const size_t n = e.size();
  std::vector<double> xs(n);
  for (size_t i = 0; i < n; ++i) xs[i] = std::sin(0.01 * static_cast<double>(i));  // a slow regressor
  double p[2] = {0.0, 0.0};
  ceres::Problem problem;
  UncertaintyOptions uo;
  uo.ordered_blocks.emplace_back();
  for (size_t i = 0; i < n; ++i)
    uo.ordered_blocks[0].push_back(problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<Line, 1, 2>(new Line{xs[i], 1.0 + 2.0 * xs[i] + e[i]}), nullptr, p));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);
  const std::vector<std::string> paths = {"a", "b"};
  const std::vector<double> lo = {-1e9, -1e9}, hi = {0, 0};
  const Uncertainty plain = computeUncertainty(problem, p, paths, lo, hi, s.final_cost, n, 2);
  uo.sandwich = true;
  uo.hac_lag = lag;
  const Uncertainty sand = computeUncertainty(problem, p, paths, lo, hi, s.final_cost, n, 2, uo);
  return {plain, sand};
}

TEST(Sandwich, EqualsThePlainCovarianceForWhiteResiduals) {
  Rng rng(7);
  std::vector<double> e(4000);
  for (auto& v : e) v = 0.1 * rng.normal();
  const auto [plain, sand] = lineFit(e, 0);
  ASSERT_TRUE(sand.sandwich);
  EXPECT_FALSE(plain.sandwich);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(sand.params[i].std_error / plain.params[i].std_error, 1.0, 0.1) << plain.params[i].path;
  EXPECT_NEAR(sand.inflation, 1.0, 0.15);
}

TEST(Sandwich, WiderForCorrelatedResiduals) {
  // AR(1) noise with rho 0.95 (correlation time ~20 rows) on a slow regressor: the
  // white-residual formula understates the spread by about sqrt((1+rho)/(1-rho)) ~ 6.
  Rng rng(8);
  std::vector<double> e(4000);
  double z = 0;
  for (auto& v : e) v = z = 0.95 * z + 0.1 * rng.normal();
  const auto [plain, sand] = lineFit(e, 100);
  ASSERT_TRUE(sand.sandwich);
  for (int i = 0; i < 2; ++i)
    EXPECT_GT(sand.params[i].std_error, 2.5 * plain.params[i].std_error) << plain.params[i].path;
  EXPECT_GT(sand.inflation, 4.0);
}

TEST(Priors, PullAWeaklyDeterminedParameterTowardTheModelWithASmallerSigma) {
  // A short noisy log determines the ankle stiffness only loosely; the model says 2.0
  // where the robot has 2.5. A 10 % prior on it pulls the fit toward 2.0, and the
  // posterior sigma is below both the prior's (0.2) and the free fit's.
  const BipedModel truth = paper({"ankle.stiffness=2.5", "ankle.damping=0.15", "knee.damping=0.03"});
  const BipedModel model = paper({"ankle.stiffness=2.0", "ankle.damping=0.15", "knee.damping=0.03"});
  RecordOptions o;
  o.duration_s = 3;
  o.rate_hz = 200;
  o.noise = 0.01;
  o.seed = 4;
  o.lqr_mass = 6.25;
  const RecordResult rec = record(truth, o);
  const std::vector<PreparedLog> logs = {asLog(rec.measured, model, false)};
  for (const std::string method : {"equation", "output"}) {
    IdentifyOptions io;
    io.fit = cli::parseFitList("ankle.stiffness,ankle.damping");
    io.method = cli::parseFitMethod(method);
    io.validate_model = false;
    const IdentifyResult free = identify(model, logs, io);
    io.prior_sigma = cli::parsePriorSigmas("ankle.stiffness=0.1");
    const IdentifyResult with = identify(model, logs, io);
    ASSERT_EQ(free.estimates.size(), 2u);
    ASSERT_EQ(with.estimates.size(), 2u);
    const ParameterEstimate &kf = free.estimates[0], &kp = with.estimates[0];
    ASSERT_TRUE(kf.identifiable && kp.identifiable) << method;
    EXPECT_EQ(kf.prior_sigma, 0.0);
    EXPECT_NEAR(kp.prior_sigma, 0.2, 1e-12) << method;
    EXPECT_LT(std::fabs(kp.value - 2.0), std::fabs(kf.value - 2.0) - 0.25 * kf.std_error)
        << method << ": free " << kf.value << " +- " << kf.std_error << ", with prior " << kp.value;
    EXPECT_LT(kp.std_error, 0.2) << method;
    // Equation error: the same residuals either way, so the extra information shows. (Output
    // error's sandwich is formed from the residuals at each fit's own end, and these
    // two ends differ by more than the prior's information: no such comparison there.)
    if (method == "equation") EXPECT_LT(kp.std_error, kf.std_error) << kf.value << " +- " << kf.std_error;
    EXPECT_TRUE(with.final().uncertainty.sandwich) << method;
    // The damping carries no prior.
    EXPECT_EQ(with.estimates[1].prior_sigma, 0.0);
  }
}

TEST(Priors, BadEntryIsOneLineNamingIt) {
  const BipedModel m = paper({"ankle.stiffness=2.5"});
  ParameterSet ps = ParameterSet::of({Target::kAnkleStiffness, Target::kKneeStiffness, Target::kShankCom});
  // Text goes through the command line's parser (the flag named), then the library
  // (the field named; the command line names the flag).
  auto message = [&](const std::string& spec, bool flags = true) -> std::string {
    try {
      ps.setPriors(cli::parsePriorSigmas(spec), m);
    } catch (const InputError& e) {
      return flags ? cli::flagMessage(e.what()) : e.what();
    }
    return "";
  };
  for (const std::string bad : {"ankle.stifness=0.1", "ankle.stiffness", "links=abc", "ankle.stiffness=-0.1",
                                "ankle.stiffness=0.1x"}) {
    const std::string msg = message(bad);
    EXPECT_NE(msg.find("--prior-sigma '" + bad + "'"), std::string::npos) << bad << ": " << msg;
    EXPECT_EQ(std::count(msg.begin(), msg.end(), '\n'), 0) << msg;
  }
  // The paper's knee has no spring: a sigma relative to 0 is refused by name.
  EXPECT_NE(message("knee.stiffness=0.1").find("--prior-sigma 'knee.stiffness=0.1': the model's knee.stiffness is 0"),
            std::string::npos);
  EXPECT_NE(message("knee.stiffness=0.1", false)
                .find("IdentifyOptions::prior_sigma 'knee.stiffness=0.1': the model's knee.stiffness is 0"),
            std::string::npos);
  // Good entries: links covers the fitted link terms only; parameters not fitted are ignored.
  EXPECT_EQ(message("ankle.stiffness=0.1, links=0.2,trunk.inertia=0.3"), "");
  EXPECT_NEAR(ps.params()[0].prior_sigma, 0.25, 1e-12);
  EXPECT_EQ(ps.params()[1].prior_sigma, 0.0);
  EXPECT_NEAR(ps.params()[2].prior_sigma, 0.2 * std::fabs(m.shank.com), 1e-12);
  EXPECT_TRUE(ps.hasPriors());
  const ParameterSet rest = ps.without({0});
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest.params()[1].path, "shank.com");
  EXPECT_NEAR(rest.params()[1].prior_sigma, 0.2 * std::fabs(m.shank.com), 1e-12);
  EXPECT_EQ(message(""), "");
  EXPECT_FALSE(ps.hasPriors());
}

}  // namespace
}  // namespace biped::identify
