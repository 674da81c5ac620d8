#include "biped/identify/settings.h"

#include <algorithm>
#include <cmath>

#include "biped/core/error.h"
#include "core/parallel.h"

namespace biped::identify {

std::vector<double> relativePriorSigmas(const std::vector<Target>& fit, const std::vector<PriorSigma>& priors) {
  std::vector<double> rel(fit.size(), 0.0);
  for (const PriorSigma& q : priors)
    for (size_t i = 0; i < fit.size(); ++i)
      if (q.names(fit[i])) rel[i] = q.rel;
  return rel;
}

std::vector<SettingsCandidate> gridCandidates(const CandidateGrid& grid) {
  std::vector<SettingsCandidate> c;
  for (const bool pooled : grid.pooled_weights)
    for (const bool offsets : grid.log_offsets)
      for (const auto& fit : grid.fits) {
        std::vector<std::vector<double>> seen;  // the σ per parameter each prior list gave this set
        for (const auto& prior : grid.priors) {
          const std::vector<double> rel = relativePriorSigmas(fit, prior);
          if (std::find(seen.begin(), seen.end(), rel) != seen.end()) continue;
          seen.push_back(rel);
          for (double w : grid.windows)
            for (double f : grid.filters) c.push_back({w, f, fit, offsets, prior, pooled});
        }
      }
  return c;
}

namespace {

// The logs prepared at one differentiator window and residual filter.
struct PreparedAt {
  double window_s, filter_s;
  std::vector<PreparedLog> logs;
};

}  // namespace

SettingsChoice chooseSettings(const BipedModel& model, const std::vector<MotionLog>& logs,
                              const IdentifyOptions& base, const std::vector<SettingsCandidate>& candidates,
                              Scorer scorer, int threads) {
  if (logs.size() < 2) throw InputError("chooseSettings: needs at least two logs to cross-validate on");
  if (candidates.empty()) throw InputError("chooseSettings: no candidates");
  if (threads < 1) throw InputError("chooseSettings: threads must be >= 1");
  SettingsChoice choice;
  choice.scorer = scorer;
  const size_t n = logs.size();
  // The scorers' view of every log, and the prior's score on it (the normalization).
  std::vector<PreparedLog> scoring(n);
  std::vector<TorqueScore> prior_b(n), prior_d(n);
  core::parallelFor(static_cast<long>(n), threads, [] { return 0; }, [&](long i, int&) {
    scoring[i] = prepareLog(logs[i], model, DifferentiatorOptions{});
    prior_b[i] = bipedScore(model, scoring[i]);
    prior_d[i] = dfkiScore(model, logs[i]);
  });
  // Each (window, filter) pair prepared once, whatever the fitted sets that share it.
  std::vector<PreparedAt> prepared;
  std::vector<size_t> prepared_of(candidates.size());
  for (size_t c = 0; c < candidates.size(); ++c) {
    size_t k = 0;
    while (k < prepared.size() && !(prepared[k].window_s == candidates[c].window_s &&
                                    prepared[k].filter_s == candidates[c].filter_s))
      ++k;
    if (k == prepared.size()) prepared.push_back({candidates[c].window_s, candidates[c].filter_s, std::vector<PreparedLog>(n)});
    prepared_of[c] = k;
  }
  core::parallelFor(static_cast<long>(prepared.size() * n), threads, [] { return 0; }, [&](long job, int&) {
    PreparedAt& p = prepared[job / n];
    DifferentiatorOptions d = base.differentiator;
    d.half_window_s = p.window_s;
    d.filter_s = p.filter_s;
    p.logs[job % n] = prepareLog(logs[job % n], model, d);
  });
  // Every (candidate, log left out) fit, in any order on any number of threads: each
  // job writes only its own slot, so the choice does not depend on `threads`.
  choice.trials.resize(candidates.size());
  for (size_t c = 0; c < candidates.size(); ++c) {
    choice.trials[c].candidate = candidates[c];
    choice.trials[c].biped.resize(n);
    choice.trials[c].dfki.resize(n);
  }
  core::parallelFor(static_cast<long>(candidates.size() * n), threads, [] { return 0; }, [&](long job, int&) {
    const size_t c = job / n, out = job % n;
    IdentifyOptions o = base;
    o.fit = candidates[c].fit;
    o.differentiator.half_window_s = candidates[c].window_s;
    o.differentiator.filter_s = candidates[c].filter_s;
    o.equation.log_offsets = candidates[c].log_offsets;
    o.equation.pooled_weights = candidates[c].pooled_weights;
    o.prior_sigma = candidates[c].prior_sigma;
    o.validate_model = false;
    o.log_consistency = false;
    const std::vector<PreparedLog>& all = prepared[prepared_of[c]].logs;
    std::vector<PreparedLog> train;
    for (size_t i = 0; i < n; ++i)
      if (i != out) train.push_back(all[i]);
    const IdentifyResult r = identify(model, train, o);
    choice.trials[c].biped[out] = bipedScore(r.calibrated, scoring[out]);
    choice.trials[c].dfki[out] = dfkiScore(r.calibrated, logs[out]);
  });
  double best = INFINITY;
  for (SettingsTrial& t : choice.trials) {
    double total = 0;
    for (size_t out = 0; out < n; ++out) {
      const double b = t.biped[out].pooled / prior_b[out].pooled, d = t.dfki[out].pooled / prior_d[out].pooled;
      total += scorer == Scorer::kBiped ? b : scorer == Scorer::kDfki ? d : 0.5 * (b + d);
    }
    t.score = total / static_cast<double>(n);
    if (t.score < best) best = t.score, choice.best = t.candidate;
  }
  return choice;
}

}  // namespace biped::identify
