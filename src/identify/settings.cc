#include "biped/identify/settings.h"

#include <cmath>

#include "biped/core/error.h"

namespace biped::identify {

std::vector<SettingsCandidate> defaultCandidates(const std::vector<std::vector<Target>>& fits) {
  std::vector<SettingsCandidate> c;
  for (const auto& fit : fits)
    for (double w : {0.03, 0.05, 0.08})
      for (double f : {0.05, 0.1, 0.15}) c.push_back({w, f, fit});
  return c;
}

SettingsChoice chooseSettings(const BipedModel& model, const std::vector<MotionLog>& logs,
                              const IdentifyOptions& base, const std::vector<SettingsCandidate>& candidates,
                              Scorer scorer) {
  if (logs.size() < 2) throw InputError("chooseSettings: needs at least two logs to cross-validate on");
  if (candidates.empty()) throw InputError("chooseSettings: no candidates");
  SettingsChoice choice;
  choice.scorer = scorer;
  // The scorers' view of every log, and the prior's score on it (the normalization).
  std::vector<PreparedLog> scoring;
  std::vector<TorqueScore> prior_b, prior_d;
  for (const auto& L : logs) {
    scoring.push_back(prepareLog(L, model, DifferentiatorOptions{}));
    prior_b.push_back(bipedScore(model, scoring.back()));
    prior_d.push_back(dfkiScore(model, L));
  }
  double best = INFINITY;
  for (const auto& c : candidates) {
    IdentifyOptions o = base;
    o.fit = c.fit;
    o.differentiator.half_window_s = c.window_s;
    o.differentiator.filter_s = c.filter_s;
    o.validate_model = false;
    std::vector<PreparedLog> prepared;
    for (const auto& L : logs) prepared.push_back(prepareLog(L, model, o.differentiator));
    SettingsTrial t;
    t.candidate = c;
    double total = 0;
    for (size_t out = 0; out < logs.size(); ++out) {
      std::vector<PreparedLog> train;
      for (size_t i = 0; i < logs.size(); ++i)
        if (i != out) train.push_back(prepared[i]);
      const IdentifyResult r = identify(model, train, o);
      t.biped.push_back(bipedScore(r.calibrated, scoring[out]));
      t.dfki.push_back(dfkiScore(r.calibrated, logs[out]));
      const double b = t.biped.back().pooled / prior_b[out].pooled, d = t.dfki.back().pooled / prior_d[out].pooled;
      total += scorer == Scorer::kBiped ? b : scorer == Scorer::kDfki ? d : 0.5 * (b + d);
    }
    t.score = total / static_cast<double>(logs.size());
    if (t.score < best) best = t.score, choice.best = c;
    choice.trials.push_back(t);
  }
  return choice;
}

}  // namespace biped::identify
