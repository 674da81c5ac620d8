// biped identify: fit joint (and optionally link) parameters of a model to recorded
// logs; writes the calibrated model, and identify.json, plots and the Ceres summary
// in the report folder (report/identify_output.h).
#include <cstdio>
#include <string>

#include "biped/identify/identify.h"
#include "biped/identify/score.h"
#include "biped/identify/settings.h"
#include "biped/core/error.h"
#include "biped/model/model_yaml.h"
#include "cli/command.h"
#include "biped/io/atomic_file.h"
#include "cli/identify_options.h"
#include "cli/progress.h"
#include "report/identify_output.h"

namespace biped::cli {
namespace {

struct Args {
  ModelArgs model;
  std::vector<std::string> logs;
  std::vector<std::string> holdout;
  std::vector<std::string> compare;
  std::string columns;
  std::string timing;          // overrides the map's torque_timing
  double controller_rate = 0;  // held_sampled
  std::string out;
  std::string report;
  std::string score = "both";
  std::string settings = "given";
  int threads = 2;
  std::vector<std::string> fit_candidates;
  std::vector<std::string> prior_sigma_candidates;  // each a --prior-sigma spec
  std::vector<double> window_candidates;  // s (empty: CandidateGrid's)
  std::vector<double> filter_candidates;  // s (empty: CandidateGrid's)
  std::string joint_weights = "separate";  // separate, pooled, or auto (--settings auto chooses)
  std::string log_offsets = "none";  // none, per_log, or auto (--settings auto chooses)
  std::string oe_covariance = "sandwich";  // output error's covariance (OutputErrorOptions::sandwich)
  // The typed options' text, parsed into `opt` (identify_options.h).
  std::string fit = fitListText(identify::IdentifyOptions().fit);
  std::string method = "both";
  std::string prior_sigma;
  std::string rates = "auto";
  identify::IdentifyOptions opt;
};

identify::ColumnMap columnMap(const Args& a) {
  identify::ColumnMap map = a.columns.empty() ? identify::specColumnMap() : identify::readColumnMap(a.columns);
  if (!a.timing.empty()) {
    map.timing = a.timing == "zoh" ? identify::TorqueTiming::kZoh
                 : a.timing == "sample" ? identify::TorqueTiming::kSample
                                        : identify::TorqueTiming::kHeldSampled;
  }
  if (a.controller_rate > 0) map.controller_rate_hz = a.controller_rate;
  if (map.timing == identify::TorqueTiming::kHeldSampled && !(map.controller_rate_hz > 0))
    throw InputError("--torque-timing held_sampled: give --controller-rate HZ (or controller_rate in the map)");
  return map;
}

// A candidate as the trials and the choice print it.
std::string candidateText(const identify::SettingsCandidate& c) {
  char head[64];
  std::snprintf(head, sizeof head, "window %.3g s, filter %.3g s, fit ", c.window_s, c.filter_s);
  const std::string prior = priorSigmaText(c.prior_sigma);
  return head + fitListText(c.fit) + (prior.empty() ? "" : ", prior " + prior) + (c.log_offsets ? ", log offsets" : "") +
         (c.pooled_weights ? ", pooled weights" : "");
}

// --settings auto: the window, filter, fitted set and priors by cross-validation inside
// the fit logs (settings.h); prints the trials and returns them for identify.json.
identify::ResultSettings chooseSettings(const Args& a, const BipedModel& model, const identify::ColumnMap& map,
                                        identify::IdentifyOptions& opt) {
  std::vector<std::vector<identify::Target>> fits;
  for (const auto& f : a.fit_candidates) fits.push_back(parseFitList(f, "--fit-candidates"));
  if (fits.empty()) fits.push_back(opt.fit);
  std::vector<std::vector<identify::PriorSigma>> priors;
  for (const auto& p : a.prior_sigma_candidates) priors.push_back(parsePriorSigmas(p));
  if (priors.empty()) priors.push_back(opt.prior_sigma);
  // A candidate prior the model cannot take (a value of 0) fails before any log is read.
  for (const auto& p : priors)
    for (const auto& f : fits) identify::ParameterSet::of(f).setPriors(p, model);
  std::vector<identify::MotionLog> raw;
  for (const auto& path : a.logs) raw.push_back(identify::readMotionLog(path, map));
  if (raw.size() < 2) throw InputError("--settings auto: needs at least two --log files to cross-validate on");
  identify::CandidateGrid grid;
  grid.fits = fits;
  grid.priors = priors;
  grid.log_offsets = a.log_offsets == "auto" ? std::vector<bool>{false, true}
                                             : std::vector<bool>{opt.equation.log_offsets};
  if (!a.window_candidates.empty()) grid.windows = a.window_candidates;
  if (!a.filter_candidates.empty()) grid.filters = a.filter_candidates;
  grid.pooled_weights = a.joint_weights == "auto" ? std::vector<bool>{false, true}
                                                  : std::vector<bool>{opt.equation.pooled_weights};
  const auto candidates = identify::gridCandidates(grid);
  const auto choice = identify::chooseSettings(model, raw, opt, candidates, parseScorer(a.score), a.threads);
  std::printf("settings by cross-validation inside the %zu fit logs (each left out in turn), score %s "
              "(held-out RMSE relative to the prior's):\n", raw.size(), a.score.c_str());
  identify::ResultSettings out;
  for (const auto& t : choice.trials) {
    std::printf("  %s: %.4f\n", candidateText(t.candidate).c_str(), t.score);
    out.trials.push_back({t.candidate.window_s, t.candidate.filter_s, fitListText(t.candidate.fit),
                          t.candidate.log_offsets, t.candidate.pooled_weights,
                          priorSigmaText(t.candidate.prior_sigma), t.score});
  }
  opt.fit = choice.best.fit;
  opt.equation.log_offsets = choice.best.log_offsets;
  opt.equation.pooled_weights = choice.best.pooled_weights;
  opt.prior_sigma = choice.best.prior_sigma;
  out.prior_sigma = priorSigmaText(opt.prior_sigma);
  out.log_offsets = choice.best.log_offsets;
  out.pooled_weights = choice.best.pooled_weights;
  opt.differentiator.half_window_s = choice.best.window_s;
  opt.differentiator.filter_s = choice.best.filter_s;
  out.score = a.score;
  out.window = choice.best.window_s;
  out.filter = choice.best.filter_s;
  out.fit = fitListText(choice.best.fit);
  std::printf("chosen: %s\n", candidateText(choice.best).c_str());
  return out;
}

// What the fit printed: the logs, the starts, the noise levels, the table, warnings.
void printFit(const identify::IdentifyResult& r, const std::vector<identify::PreparedLog>& logs) {
  for (const auto& n : r.log_notes) std::printf("log %s\n", n.c_str());
  if (r.has_equation && r.has_output) {
    std::printf("equation error (a start for output error):");
    for (size_t i = 0; i < r.equation.values.size(); ++i)
      std::printf(" %s=%.6g", r.params.params()[i].path.c_str(), r.equation.values[i]);
    std::printf(" (%.3f s)\n", r.equation.seconds);
  }
  for (const auto& s : r.starts)
    std::printf("output error from %s: cost %.6g%s\n", s.from.c_str(), s.cost, s.converged ? "" : " (not converged)");
  if (r.has_output)
    for (size_t i = 0; i < r.output.noise.size(); ++i) {
      std::printf("output error noise levels, %s:", logs[i].log.source.c_str());
      const char* names[4] = {"theta1", "theta2", "omega1", "omega2"};
      for (size_t c = 0; c < r.output.noise[i].size(); ++c) std::printf(" %s %.3g", names[c], r.output.noise[i][c]);
      std::printf("\n");
    }
  std::fputs(report::identifyTable(r).c_str(), stdout);
  std::fputs(report::validationSummary(r.validation).c_str(), stdout);
  for (const auto& w : r.warnings) std::fprintf(stderr, "WARNING: %s\n", w.c_str());
}

// --holdout: both scores of the calibrated model, the prior and --compare models.
identify::ResultHoldout scoreHoldout(const Args& a, const identify::ColumnMap& map, const BipedModel& model,
                                     const BipedModel& calibrated) {
  std::vector<identify::MotionLog> held;
  for (const auto& path : a.holdout) held.push_back(identify::readMotionLog(path, map));
  std::vector<std::pair<std::string, BipedModel>> models = {{"calibrated (" + a.out + ")", calibrated},
                                                            {"prior (" + a.model.path + ")", model}};
  for (const auto& c : a.compare) models.emplace_back(c, loadModel(c));
  identify::ResultHoldout h;
  h.logs = a.holdout;
  h.models = identify::scoreModels(models, held);
  std::printf("held-out logs:");
  for (const auto& v : a.holdout) std::printf(" %s", v.c_str());
  std::printf("\n%s", report::holdoutTable(h.models).c_str());
  return h;
}

void run(const Args& a) {
  a.opt.validate();  // a bad --fit fails before any log is read
  const BipedModel model = a.model.load();
  // A bad --prior-sigma entry fails before any log is read.
  identify::ParameterSet::of(a.opt.fit).setPriors(a.opt.prior_sigma, model);
  const identify::ColumnMap map = columnMap(a);
  identify::IdentifyOptions opt = a.opt;
  identify::ResultSettings settings;
  if (a.settings == "auto") settings = chooseSettings(a, model, map, opt);
  std::vector<identify::PreparedLog> logs;
  for (const auto& path : a.logs)
    logs.push_back(identify::prepareLog(identify::readMotionLog(path, map), model, opt.differentiator));
  // Output error's Ceres iterations on a terminal (each solve counts from 0 again).
  identify::IdentifyResult r;
  {
    ProgressBar bar("output error, iterations of a solve", opt.output.max_iterations);
    if (bar.active() && opt.method != identify::FitMethod::kEquation)
      opt.output.progress = [&bar](int it, double) { bar.update(it); };
    r = identify::identify(model, logs, opt);
  }
  std::string header = "calibrated by biped identify (method " + std::string(identify::methodName(opt.method)) +
                       ", fit " + fitListText(opt.fit) + ") from";
  for (const auto& l : a.logs) header += " " + l;
  header += "; prior " + a.model.path;
  writeModel(a.out, r.calibrated, header);
  printFit(r, logs);
  std::printf("wrote %s\n", a.out.c_str());
  identify::Result result = identify::resultOf(r);
  result.has_settings = a.settings == "auto";
  result.settings = settings;
  if (!a.holdout.empty()) {
    result.has_holdout = true;
    result.holdout = scoreHoldout(a, map, model, r.calibrated);
  }
  if (!a.report.empty()) {
    report::writeIdentifyReport(r, result, logs, a.report);
    std::printf("report in %s (identify.json, ceres_summary.txt, torque_fit.svg, torque_residuals.svg%s%s)\n",
                io::joinPath(a.report, "").c_str(), r.has_output ? ", angle_fit.svg" : "", r.validation.done ? ", validation.svg" : "");
  }
}

// The logs, their columns and timing, the held-out logs and --settings.
void addLogOptions(CLI::App* cmd, const std::shared_ptr<Args>& args) {
  cmd->add_option("--log", args->logs, "Recorded log CSV (repeatable)")->required()->take_all();
  cmd->add_option("--holdout,--validate", args->holdout,
                  "Held-out log (repeatable): score how well each model predicts its torques (both scorers)")
      ->take_all();
  cmd->add_option("--compare", args->compare,
                  "Another model file (repeatable) to score on the --holdout logs by the same code")
      ->take_all();
  cmd->add_option("--columns", args->columns,
                  "Column map YAML for logs with other column names, units, signs or angle references");
  cmd->add_option("--torque-timing", args->timing,
                  "Override the torque timing: zoh (held from each row), sample (interpolated), held_sampled "
                  "(a held command of a controller with its own clock, read at the rows; needs --controller-rate)")
      ->check(CLI::IsMember({"zoh", "sample", "held_sampled"}));
  cmd->add_option("--controller-rate", args->controller_rate,
                  "held_sampled: the rate of the controller whose held command the torque column samples, Hz");
  cmd->add_option("--settings", args->settings,
                  "given (the options as set) or auto (window, filter and --fit-candidates chosen by "
                  "cross-validation inside the --log files: each left out in turn)")
      ->check(CLI::IsMember({"given", "auto"}))
      ->capture_default_str();
  cmd->add_option("--score", args->score,
                  "Scorer of --settings auto: biped (the project's), dfki (theirs: 8 Hz Butterworth, central "
                  "differences, 0.2 s trimmed) or both")
      ->check(CLI::IsMember({"biped", "dfki", "both"}))
      ->capture_default_str();
  addThreadsOption(cmd, args->threads, "Fits of --settings auto run at once");
  cmd->add_option("--log-offsets", args->log_offsets,
                  "Equation error: none, per_log (each log's torques may carry their own constant offset per "
                  "joint, a sensor zero that changes between runs: left out of the fit, not put in the model) "
                  "or auto (--settings auto tries both)")
      ->check(CLI::IsMember({"none", "per_log", "auto"}))
      ->capture_default_str();
  cmd->add_option("--joint-weights", args->joint_weights,
                  "Equation error: separate (each joint's equation weighted by its own residual spread), "
                  "pooled (both by their pooled spread, N m for N m as the scorers pool them) or auto "
                  "(--settings auto tries both)")
      ->check(CLI::IsMember({"separate", "pooled", "auto"}))
      ->capture_default_str();
  cmd->add_option("--fit-candidates", args->fit_candidates,
                  "--settings auto: alternative parameter sets to choose among (repeatable; default: --fit)")
      ->take_all();
  cmd->add_option("--prior-sigma-candidates", args->prior_sigma_candidates,
                  "--settings auto: alternative --prior-sigma specs to choose among, each with every fitted set "
                  "it changes (default: --prior-sigma)")
      ->take_all();
  cmd->add_option("--window-candidates", args->window_candidates,
                  "--settings auto: differentiator half windows to choose among, s (default: 0.03 0.05 0.08)")
      ->take_all()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--filter-candidates", args->filter_candidates,
                  "--settings auto: residual filter half windows to choose among, s, 0: off (default: 0.05 0.1 "
                  "0.15)")
      ->take_all()
      ->check(CLI::NonNegativeNumber);
}

// What is fitted, how, and where it goes.
void addFitOptions(CLI::App* cmd, const std::shared_ptr<Args>& args) {
  cmd->add_option("--fit", args->fit,
                  "Comma-separated model fields to fit: {ankle,knee}.{stiffness,damping,coulomb,"
                  "coulomb_velocity,armature,delay,torque_gain}, {shank,trunk}.{mass,com,inertia}")
      ->capture_default_str();
  cmd->add_option("--prior-sigma", args->prior_sigma,
                  "Gaussian priors centred on the model's values: PATH=REL,... or links=REL (every fitted "
                  "{shank,trunk}.{mass,com,inertia}), REL the prior's sigma relative to the model's value");
  cmd->add_option("--oe-covariance", args->oe_covariance,
                  "Output error's covariance: sandwich (segment clusters, 0.2 s correlated) or plain "
                  "(white residuals)")
      ->check(CLI::IsMember({"sandwich", "plain"}))
      ->capture_default_str();
  cmd->add_option("--method", args->method,
                  "equation (inverse dynamics on smoothed derivatives), output (multiple shooting "
                  "through the twin), or both (output error from the equation-error fit and from the prior)")
      ->check(CLI::IsMember({"equation", "output", "both"}))
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Calibrated model YAML to write")->required();
  cmd->add_option("--report", args->report, "Folder for identify.json, plots and the Ceres summary");
}

// The differentiator's and the solvers' settings.
void addSolverOptions(CLI::App* cmd, const std::shared_ptr<Args>& args) {
  auto& o = args->opt;
  cmd->add_option("--window", o.differentiator.half_window_s,
                  "Differentiator half window H in s (local polynomial over t +- H)")
      ->capture_default_str();
  cmd->add_option("--degree", o.differentiator.degree, "Differentiator polynomial degree")->capture_default_str();
  cmd->add_option("--filter", o.differentiator.filter_s,
                  "Equation error: low-pass both sides of the equation over t +- this many s (0: off)")
      ->capture_default_str();
  cmd->add_option("--rates", args->rates,
                  "Velocity columns: auto (use them where quieter), angles (ignore them), rates")
      ->check(CLI::IsMember({"auto", "angles", "rates"}))
      ->capture_default_str();
  cmd->add_option("--outlier-z", o.differentiator.outlier_z,
                  "Robust z-score above which a sample is rejected (0: keep all)")
      ->capture_default_str();
  cmd->add_option("--segment", o.output.segment_s, "Output error: segment length in s")->capture_default_str();
  cmd->add_option("--continuity-angle", o.output.continuity_angle,
                  "Output error: allowed angle defect between segments in rad (0: independent segments)")
      ->capture_default_str();
  cmd->add_option("--continuity-rate", o.output.continuity_rate,
                  "Output error: allowed rate defect between segments in rad/s")
      ->capture_default_str();
  cmd->add_option("--substep", o.output.max_substep_s, "Output error: largest RK4 step in s")->capture_default_str();
  cmd->add_option("--huber", o.equation.huber, "Equation error: Huber width in residual sigmas")
      ->capture_default_str();
  cmd->add_flag("--no-delay-grid", [args](std::int64_t) { args->opt.delay_grid = false; },
                "Fitted delays: no output-error start from the delay grid (0..20 ms)");
  cmd->add_flag("--no-validation", [args](std::int64_t) { args->opt.validate_model = false; },
                "Skip the residual tests after the fit");
  cmd->add_flag("--no-log-consistency", [args](std::int64_t) { args->opt.log_consistency = false; },
                "With two logs or more: skip fitting each log alone to test whether they agree");
  cmd->add_flag("--verbose", o.equation.verbose, "Print the Ceres iterations");
}

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand("identify",
                                  "Fit joint parameters (stiffness, damping, friction, armature, delay, link "
                                  "inertia) to recorded logs, with standard errors and model validation");
  addModelOptions(cmd, args->model);
  addLogOptions(cmd, args);
  addFitOptions(cmd, args);
  addSolverOptions(cmd, args);
  cmd->callback([args] {
    auto& opt = args->opt;
    opt.output.verbose = opt.equation.verbose;
    opt.output.sandwich = args->oe_covariance == "sandwich";
    opt.fit = parseFitList(args->fit);
    opt.method = parseFitMethod(args->method);
    opt.prior_sigma = parsePriorSigmas(args->prior_sigma);
    opt.differentiator.use_rates = parseRateUse(args->rates);
    if ((!args->window_candidates.empty() || !args->filter_candidates.empty()) && args->settings != "auto")
      throw InputError("--window-candidates, --filter-candidates: need --settings auto (the cross-validation chooses)");
    if (!args->prior_sigma_candidates.empty() && args->settings != "auto")
      throw InputError("--prior-sigma-candidates: needs --settings auto (the cross-validation chooses)");
    if (args->log_offsets == "auto" && args->settings != "auto")
      throw InputError("--log-offsets auto: needs --settings auto (the cross-validation chooses)");
    opt.equation.log_offsets = args->log_offsets == "per_log";
    if (args->joint_weights == "auto" && args->settings != "auto")
      throw InputError("--joint-weights auto: needs --settings auto (the cross-validation chooses)");
    opt.equation.pooled_weights = args->joint_weights == "pooled";
    if (args->log_offsets != "none" && opt.method != identify::FitMethod::kEquation)
      throw InputError("--log-offsets " + args->log_offsets + ": an equation-error term, needs --method equation");
    run(*args);
  });
}

}  // namespace

BIPED_COMMAND("identify", setup);

}  // namespace biped::cli
