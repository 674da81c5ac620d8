#pragma once
// Settings chosen by cross-validation inside the fit logs (`biped identify --settings
// auto`): every candidate (differentiator window, residual filter, the fitted set, the
// width of its Gaussian priors) is
// fitted on all fit logs but one and scored on the one left out, in turn; the candidate
// with the best pooled held-out score wins and is then fitted on all of them. Nothing
// outside the fit logs is looked at, so a log held out from the whole run stays held
// out. Scores: the project's, DFKI's, or both (each relative to the prior's score on
// the same fold, averaged, so the two scorers weigh alike).
#include <string>
#include <vector>

#include "biped/identify/identify.h"
#include "biped/identify/score.h"

namespace biped::identify {

struct SettingsCandidate {
  double window_s = 0.05;  // differentiator half window
  double filter_s = 0.1;   // equation-error residual filter half window
  std::vector<Target> fit; // parameters fitted
  bool log_offsets = false; // FitOptions::log_offsets
  std::vector<PriorSigma> prior_sigma;  // IdentifyOptions::prior_sigma (empty: none)
  bool pooled_weights = false;          // FitOptions::pooled_weights
};

// Which held-out score ranks the candidates: the project's, DFKI's, or both.
enum class Scorer { kBiped, kDfki, kBoth };

struct SettingsTrial {
  SettingsCandidate candidate;
  double score = 0.0;                 // pooled over folds (lower is better)
  std::vector<TorqueScore> biped, dfki;  // per fold (the log left out)
};

struct SettingsChoice {
  SettingsCandidate best;
  Scorer scorer = Scorer::kBoth;
  std::vector<SettingsTrial> trials;  // in candidate order
};

// The axes of the candidates' grid; every combination is one candidate.
struct CandidateGrid {
  std::vector<std::vector<Target>> fits;             // fitted sets
  std::vector<bool> log_offsets{false};              // FitOptions::log_offsets
  std::vector<std::vector<PriorSigma>> priors{{}};   // each a whole prior_sigma list
  std::vector<double> windows{0.03, 0.05, 0.08};     // s, differentiator half windows
  std::vector<double> filters{0.05, 0.1, 0.15};      // s, residual filter half windows
  std::vector<bool> pooled_weights{false};           // FitOptions::pooled_weights
};

// The candidates of `grid`. A prior list that gives a fitted set the same σ per
// parameter as an earlier one (e.g. a set with no link terms under two link widths) is
// not tried again for that set.
std::vector<SettingsCandidate> gridCandidates(const CandidateGrid& grid);
// The relative σ (0: none) each of `fit` gets from `priors` (setPriors' rule: the last
// entry that names a parameter wins).
std::vector<double> relativePriorSigmas(const std::vector<Target>& fit, const std::vector<PriorSigma>& priors);

// Needs at least two logs and a candidate (InputError otherwise). `base` gives
// everything but the candidate's fields. The fits run on up to `threads` threads; the
// choice and every trial are the same bytes on any number.
SettingsChoice chooseSettings(const BipedModel& model, const std::vector<MotionLog>& logs,
                              const IdentifyOptions& base, const std::vector<SettingsCandidate>& candidates,
                              Scorer scorer, int threads = 1);

}  // namespace biped::identify
