#pragma once
// The result of an identification as identify.json holds it: the values with their
// standard errors, intervals and flags, the covariance, the model validation, the
// output-error starts, warnings and, when asked for, the settings chosen and the
// held-out scores. One writer (toJson, writeResult: `biped identify`, the Python
// bindings) and one reader (readResult: `biped train --uncertainty`, learn/randomize.h).
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "biped/identify/identify.h"
#include "biped/identify/score.h"
#include "biped/io/json.h"

namespace biped::identify {

// One entry under "parameters" (or "equation_error.parameters").
struct ResultParameter {
  std::string path;
  double value = 0.0;
  bool identifiable = false;
  double std_error = std::nan("");  // NaN (null) when not identifiable
  double lo = std::nan(""), hi = std::nan("");  // "ci95"
  bool weakly_determined = false, at_bound = false, trustworthy = true;
  double prior_sigma = 0.0;  // 0: no Gaussian prior (then prior_dominated is not written)
  bool prior_dominated = false;
  double prior = std::nan("");  // the model's value before the fit
  std::string unit;             // "" not written
  std::string note;             // "" not written
};

// The equation-error fit when output error followed it ("equation_error").
struct ResultEquationFit {
  std::vector<ResultParameter> parameters;
  double rms_residual = 0.0;
  std::string rms_units;
  size_t samples = 0;
  bool converged = false;
  double seconds = 0.0;
};

// `--settings auto`: the candidates' scores and the one chosen ("settings").
struct ResultSettings {
  struct Trial {
    double window = 0.0, filter = 0.0;
    std::string fit;  // "a.b,c.d"
    bool log_offsets = false;
    bool pooled_weights = false;
    std::string prior_sigma;  // "links=0.1" as --prior-sigma writes it ("" none)
    double score = 0.0;
  };
  std::string score;  // the scorer: biped, dfki or both
  double window = 0.0, filter = 0.0;
  std::string fit;
  bool log_offsets = false;  // FitOptions::log_offsets of the one chosen
  bool pooled_weights = false;  // FitOptions::pooled_weights of the one chosen
  std::string prior_sigma;   // the chosen candidate's priors ("" none)
  std::vector<Trial> trials;
};

// `--holdout`: both scores of every model on the held-out logs ("holdout").
struct ResultHoldout {
  std::vector<std::string> logs;
  std::vector<HoldoutScore> models;
};

struct Result {
  std::string source;  // the file it was read from ("" when made here)
  std::vector<ResultParameter> parameters;  // in the fit's order
  double rms_residual = 0.0;
  size_t samples = 0;
  bool converged = false;
  std::string method;  // equation, output or both
  std::string rms_residual_units;
  double residual_sigma2 = 0.0, reciprocal_condition = 0.0;
  std::string covariance_estimator;  // sandwich or white
  double covariance_inflation = 1.0;
  // The covariance of the parameters with an interval (their paths; the parameters'
  // units). A file without one has has_covariance false.
  bool has_covariance = true;
  std::vector<std::string> covariance_parameters;
  std::vector<std::vector<double>> covariance;
  std::vector<std::vector<double>> correlation;  // of every parameter, in their order; empty: none
  Validation validation;  // read back: done, passed, max_lag, findings (not the tests)
  std::vector<OutputStart> starts;  // written only
  std::vector<std::string> warnings, logs;
  bool has_equation_error = false;
  ResultEquationFit equation_error;  // written only
  double seconds = 0.0;
  bool has_settings = false;
  ResultSettings settings;
  bool has_holdout = false;
  ResultHoldout holdout;  // written only
  LogConsistency between_logs;  // written only, when done ("between_logs")
};

// The result of a run, as identify.json holds it.
Result resultOf(const IdentifyResult& r);

io::Json toJson(const Result& r);
io::Json validationJson(const Validation& v);
// `path` (e.g. DIR/identify.json), written atomically.
void writeResult(const std::string& path, const Result& r);

// Reads identify.json (of biped identify, or a file with at least "parameters" {name:
// {value, std_error}} and optionally "covariance" {"parameters", "matrix"} or
// "correlation"). Throws InputError naming the file and the key on a malformed file
// (a covariance or correlation of the wrong shape included).
Result readResult(const std::string& path);

}  // namespace biped::identify
