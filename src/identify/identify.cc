#include "biped/identify/identify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "biped/core/error.h"

namespace biped::identify {
namespace {

std::string g(double v, int prec = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", prec, v);
  return buf;
}

// The warning of a fit Ceres did not see converge. Output error that stopped at its
// iteration cap says how far the values still moved over its last iterations, in
// standard errors: a creep of a few thousandths of an interval is not a fit to distrust,
// a move of a sizeable fraction is.
std::string notConverged(const FitResult& f) {
  std::string w = f.method + " error fit did not converge (see the Ceres summary)";
  if (f.creep_iterations <= 0 || f.creep_values.size() != f.uncertainty.params.size()) return w;
  double worst = -1;
  std::string at;
  for (size_t i = 0; i < f.creep_values.size(); ++i) {
    const ParameterEstimate& e = f.uncertainty.params[i];
    if (!e.identifiable || !(e.std_error > 0)) continue;
    const double r = std::fabs(f.creep_values[i]) / e.std_error;
    if (r > worst) worst = r, at = e.path;
  }
  if (worst < 0) return w;
  return w + ": it stopped at its iteration cap; over its last " + std::to_string(f.creep_iterations) +
         " iterations the cost fell by " + g(-f.creep_cost, 3) + " and the values moved by at most " +
         g(worst, 2) + " standard errors (" + at + ")";
}

std::string logNote(const PreparedLog& L) {
  const auto& s = L.smooth;
  std::string n = L.log.source + ": " + std::to_string(L.log.size()) + " rows, " +
                  g(L.log.t.back() - L.log.t.front(), 4) + " s, noise theta " + g(s.angle_noise[0], 3) + "/" +
                  g(s.angle_noise[1], 3) + " rad" +
                  (L.log.hasVelocities() ? ", omega " + g(s.rate_noise[0], 3) + "/" + g(s.rate_noise[1], 3) + " rad/s"
                                         : ", no velocity columns") +
                  ", " + std::to_string(s.outliers) + " outlier rows, derivatives from " +
                  (s.rates_used ? "rates" : "angles") + ", torque " + timingName(L.log.timing);
  if (L.log.timing == TorqueTiming::kHeldSampled)
    n += " (controller " + g(1.0 / L.clock.period_s, 6) + " Hz, phase " + g(1e3 * L.clock.phase_s, 4) + " ms, " +
         std::to_string(L.clock.switches_unexplained) + " changes between rows without a controller instant)";
  for (int j = 0; j < 2; ++j) {
    const TorqueSignal& sig = L.torque[j];
    const size_t unseen = static_cast<size_t>(std::count(sig.unseen.begin(), sig.unseen.end(), uint8_t{1}));
    if (unseen > 0 && sig.unseen_sigma > 0)
      n += ", tau" + std::to_string(j + 1) + ": " + std::to_string(unseen) + " of " + std::to_string(sig.knot.size()) +
           " commands unseen (prior: mean of the seen within +-" + std::to_string(sig.unseen_window) +
           " instants, sigma " + g(sig.unseen_sigma, 3) + " N m)";
  }
  return n;
}

// The delay grid of IdentifyOptions::delay_grid: 0 .. kGridPoints·kGridStepS s.
constexpr double kGridStepS = 0.0025;
constexpr int kGridPoints = 8;
constexpr int kGridIterations = 10;

}  // namespace

const char* methodName(FitMethod m) {
  switch (m) {
    case FitMethod::kEquation: return "equation";
    case FitMethod::kOutput: return "output";
    case FitMethod::kBoth: break;
  }
  return "both";
}

void IdentifyOptions::validate() const {
  ParameterSet::of(fit);
  if (!(output.segment_s > 0)) throw InputError("IdentifyOptions::output.segment_s must be > 0 s");
  if (!(output.max_substep_s > 0)) throw InputError("IdentifyOptions::output.max_substep_s must be > 0 s");
  if (!(equation.huber > 0)) throw InputError("IdentifyOptions::equation.huber must be > 0");
  if (equation.log_offsets && method != FitMethod::kEquation)
    throw InputError("IdentifyOptions::equation.log_offsets: the logs' torque offsets are an equation-error "
                     "term (method equation); output error takes the torque as the plant's input");
  if (equation.pooled_weights && method != FitMethod::kEquation)
    throw InputError("IdentifyOptions::equation.pooled_weights: weighs the equations of equation error "
                     "(method equation)");
}

namespace {

void checkTrunkMass(const ParameterSet& ps, const std::vector<PreparedLog>& logs) {
  if (!ps.fitsTrunkMass()) return;
  for (const auto& L : logs)
    if (!L.log.trunk_mass.empty())
      for (size_t i = 1; i < L.log.size(); ++i)
        if (L.log.trunk_mass[i] != L.log.trunk_mass[0])
          throw InputError(L.log.where(i) + ": column 'trunk_mass' varies; trunk.mass can only be "
                           "fitted on logs with a constant trunk mass");
}

// The best point of the delay grid: short output-error solves (no re-weighting, so
// every cost is on the same noise levels) from every fitted delay at 0 .. 20 ms.
std::pair<double, std::vector<double>> delayGridStart(const BipedModel& model, const ParameterSet& ps,
                                                      const std::vector<PreparedLog>& logs,
                                                      const std::vector<double>& prior, const IdentifyOptions& o) {
  OutputErrorOptions go = o.output;
  go.max_iterations = kGridIterations;
  go.reweight_passes = 0;
  go.uncertainty = false;
  go.progress = nullptr;
  double best = INFINITY, best_d = 0;
  std::vector<double> best_x;
  for (int k = 0; k <= kGridPoints; ++k) {
    const double d = kGridStepS * k;
    std::vector<double> x0 = prior;
    for (int i : ps.delayIndices()) x0[static_cast<size_t>(i)] = d;
    const FitResult f = fitOutputError(model, ps, logs, ps.clamp(x0), go);
    if (f.common_cost < best) best = f.common_cost, best_d = d, best_x = f.values;
  }
  return {best_d, best_x};
}

// Fits `ps` by the method asked for. Output error is started from the equation-error
// fit, from the prior (and, with fitted delays, from the best point of a delay grid),
// and the start that ends at the lowest common-weight cost (FitResult::common_cost) is
// kept: equation error on twice-differentiated noisy positions can land far from the
// answer, and output error does not always come back from there.
void fitWith(const BipedModel& model, const ParameterSet& ps, const std::vector<PreparedLog>& logs,
             const IdentifyOptions& o, IdentifyResult& r) {
  const std::vector<double> prior = ps.clamp(ps.values(model));
  r.has_equation = r.has_output = false;
  r.starts.clear();
  std::vector<std::pair<std::string, std::vector<double>>> starts;
  if (o.method != FitMethod::kOutput) {
    r.equation = fitEquationError(model, ps, logs, prior, o.equation);
    r.has_equation = true;
    starts.emplace_back("equation error", r.equation.values);
  }
  if (o.method == FitMethod::kEquation) return;
  starts.emplace_back("prior", prior);
  if (o.delay_grid && !ps.delayIndices().empty()) {
    // The one that ends lowest continued as a start of its own.
    auto [d, x] = delayGridStart(model, ps, logs, prior, o);
    starts.emplace_back("delay grid (" + g(1e3 * d, 3) + " ms)", x);
  }
  bool have = false;
  for (const auto& [from, x0] : starts) {
    FitResult f = fitOutputError(model, ps, logs, x0, o.output);
    r.starts.push_back({from, x0, f.values, f.common_cost, f.converged});
    // Compared at common weights (FitResult::common_cost), not by each one's cost.
    if (!have || f.common_cost < r.output.common_cost) r.output = std::move(f), have = true;
  }
  r.has_output = true;
}

// The estimates in the order of --fit: the refit's, and the prior for the parameters
// fixed as structural (`fixed`); the calibrated model from them.
void mergeEstimates(const BipedModel& model, const std::vector<ParameterEstimate>& fixed,
                    const std::vector<ParameterEstimate>& est, IdentifyResult& r) {
  r.estimates.clear();
  std::vector<double> written = r.prior_values;
  for (size_t i = 0; i < r.params.size(); ++i) {
    const std::string& path = r.params.params()[i].path;
    ParameterEstimate e;
    bool found = false;
    for (const auto& x : fixed)
      if (x.path == path) e = x, found = true;
    if (!found)
      for (const auto& x : est)
        if (x.path == path) e = x, found = true;
    if (!found) continue;
    if (e.structural) {
      e.value = r.prior_values[i];
      e.note += "; kept the prior";
    }
    written[i] = e.value;
    r.estimates.push_back(e);
  }
  r.calibrated = model;
  r.params.apply(r.calibrated, written);
}

// The covariance block of the parameters with an interval.
void covarianceBlock(const FitResult& f, IdentifyResult& r) {
  if (!f.uncertainty.covariance_ok) return;
  std::vector<size_t> idx;
  for (size_t i = 0; i < f.uncertainty.params.size(); ++i)
    if (f.uncertainty.params[i].identifiable) {
      idx.push_back(i);
      r.covariance_paths.push_back(f.uncertainty.params[i].path);
    }
  for (size_t a : idx) {
    r.covariance.emplace_back();
    for (size_t b : idx) r.covariance.back().push_back(f.uncertainty.covariance[a][b]);
  }
}

// Validation: residuals of the motion simulated with the fitted model (after equation
// error, an output-error pass with the parameters held, where both torques are known).
void validateFit(const BipedModel& model, const ParameterSet& fitted, const std::vector<PreparedLog>& logs,
                 const IdentifyOptions& o, IdentifyResult& r) {
  bool both_torques = true;
  for (const auto& L : logs) both_torques = both_torques && L.log.tau1_known && L.log.tau2_known;
  if (r.has_output) {
    r.validation = validateResiduals(simulationResiduals(model, fitted, logs, r.output, o.output));
  } else if (both_torques) {
    OutputErrorOptions vo = o.output;
    vo.fix_parameters = true;
    r.validation_fit = fitOutputError(model, fitted, logs, r.equation.values, vo);
    r.validation = validateResiduals(simulationResiduals(model, fitted, logs, r.validation_fit, vo));
  }
  if (r.validation.done && !r.validation.passed) {
    for (const auto& s : r.validation.findings) r.warnings.push_back("validation: " + s);
    r.warnings.push_back("the model fails its residual tests: the intervals assume a model that fits and "
                         "are not to be trusted");
    for (auto& e : r.estimates) e.trustworthy = false;
  }
}

// Whether the logs agree on the fitted joint terms: each log fitted alone with the links
// held at the joint fit's values. A link's inertia does not change between runs; fitted
// on one log it is often not determined, and a bound it ends on there shifts the rest.
void checkLogsAgree(const BipedModel& model, const ParameterSet& fitted, const std::vector<PreparedLog>& logs,
                    const IdentifyOptions& o, IdentifyResult& r) {
  std::vector<int> links;
  for (size_t i = 0; i < fitted.size(); ++i)
    if (isLinkTerm(fitted.params()[i].target)) links.push_back(static_cast<int>(i));
  if (links.size() == fitted.size()) return;
  const ParameterSet joints = fitted.without(links);
  BipedModel base = r.calibrated;  // the fitted links; the joint terms' priors stay centred on the model
  joints.apply(base, joints.values(model));
  r.consistency = logConsistency(base, joints, logs, joints.values(r.calibrated), r.estimates, o.equation);
  for (const auto& n : r.consistency.notes) r.warnings.push_back("between logs: " + n);
  const std::string w = consistencyWarning(r.consistency);
  if (!w.empty()) r.warnings.push_back(w);
}

}  // namespace

IdentifyResult identify(const BipedModel& model, const std::vector<PreparedLog>& logs,
                        const IdentifyOptions& o) {
  o.validate();
  if (logs.empty()) throw InputError("identify: no logs given");
  IdentifyResult r;
  r.prior = model;
  r.output_options = o.output;
  r.params = ParameterSet::of(o.fit);
  r.params.setPriors(o.prior_sigma, model);
  r.prior_values = r.params.values(model);
  checkTrunkMass(r.params, logs);
  for (const auto& L : logs) {
    r.log_notes.push_back(logNote(L));
    const std::string hint = torqueTimingHint(L.log);
    if (!hint.empty()) r.warnings.push_back(hint);
    if (L.log.timing == TorqueTiming::kHeldSampled && L.clock.switches_unexplained > L.log.size() / 100)
      r.warnings.push_back(L.log.source + ": the torque changes " + std::to_string(L.clock.switches_unexplained) +
                           " times between rows with no controller instant at " + g(1.0 / L.clock.period_s) +
                           " Hz: is controller_rate right?");
  }
  // Fit; parameters the data cannot see or separate (structural) are then fixed at
  // the prior and the others refitted, so the calibrated model stays consistent.
  fitWith(model, r.params, logs, o, r);
  ParameterSet fitted = r.params;
  std::vector<ParameterEstimate> est = r.final().uncertainty.params;
  std::vector<std::string> keep;
  std::vector<ParameterEstimate> fixed;
  std::vector<int> drop;
  for (size_t i = 0; i < est.size(); ++i) {
    if (est[i].structural) fixed.push_back(est[i]), drop.push_back(static_cast<int>(i));
    else keep.push_back(est[i].path);
  }
  if (!fixed.empty() && !keep.empty()) {
    std::string names;
    for (const auto& f : fixed) names += (names.empty() ? "" : ", ") + f.path;
    r.warnings.push_back("refitted without " + names + " (kept at the prior: not identifiable from these logs)");
    fitted = r.params.without(drop);  // the priors kept
    fitWith(model, fitted, logs, o, r);
    est = r.final().uncertainty.params;
  }
  mergeEstimates(model, fixed, est, r);
  const FitResult& f = r.final();
  covarianceBlock(f, r);
  for (const auto& w : f.uncertainty.warnings) r.warnings.push_back(w);
  for (const auto& x : fixed) r.warnings.push_back(x.path + " " + x.note);
  if (!f.converged) r.warnings.push_back(notConverged(f));
  if (o.log_consistency && logs.size() >= 2) checkLogsAgree(model, fitted, logs, o, r);
  if (o.validate_model) validateFit(model, fitted, logs, o, r);
  return r;
}

std::vector<HoldoutRow> holdout(const std::vector<std::pair<std::string, BipedModel>>& models,
                                const std::vector<PreparedLog>& logs) {
  std::vector<HoldoutRow> rows;
  for (const auto& [name, m] : models) {
    HoldoutRow row;
    row.model = name;
    const TorqueRmse f = torqueRmse(m, logs, false);
    const TorqueRmse raw = torqueRmse(m, logs, true);
    double ss = 0, ssr = 0;
    int joints = 0;
    for (int j = 0; j < 2; ++j) {
      row.rmse[j] = f.joint[j];
      row.raw_rmse[j] = raw.joint[j];
      if (std::isfinite(f.joint[j])) {
        ss += f.joint[j] * f.joint[j];
        ssr += raw.joint[j] * raw.joint[j];
        ++joints;
      }
    }
    row.rmse_both = joints ? std::sqrt(ss / joints) : 0.0;
    row.raw_rmse_both = joints ? std::sqrt(ssr / joints) : 0.0;
    row.samples = f.samples;
    rows.push_back(row);
  }
  return rows;
}

}  // namespace biped::identify
