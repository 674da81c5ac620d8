#pragma once
// The identification run behind `biped identify`: fit the chosen parameters of a model
// to prepared logs by equation error, output error or both (output error started from
// the equation-error fit and from the prior, the better kept), judge what the data
// determine, validate the model by its residuals, and return all of it as data
// (IdentifyResult). Writing it out (identify.json, the table, plots) is the report
// layer's: report/identify_output.h.
#include <string>
#include <utility>
#include <vector>

#include "biped/identify/equation_error.h"
#include "biped/identify/log_consistency.h"
#include "biped/identify/output_error.h"
#include "biped/identify/validation.h"

namespace biped::identify {

// Equation error, output error, or both (output error started from the equation-error
// fit and from the prior).
enum class FitMethod { kEquation, kOutput, kBoth };
const char* methodName(FitMethod m);  // "equation", "output", "both"

struct IdentifyOptions {
  std::vector<Target> fit = {Target::kAnkleStiffness, Target::kAnkleDamping, Target::kKneeStiffness,
                             Target::kKneeDamping};
  FitMethod method = FitMethod::kBoth;
  DifferentiatorOptions differentiator;
  FitOptions equation;
  OutputErrorOptions output;
  bool validate_model = true;   // residual tests (validation.h) after the fit
  // Gaussian priors centred on the model's values (`--prior-sigma`, ParameterSet::setPriors),
  // each σ relative to the model's value; empty: none.
  std::vector<PriorSigma> prior_sigma;
  // Fitted delays: a further output-error start from the best point of a delay grid
  // (identify.cc: every fitted delay at 0, 2.5, ..., 20 ms, the rest at the prior, 10
  // iterations each). With held commands the cost has local minima about one command
  // period apart, from which a start near 0 does not always come back.
  bool delay_grid = true;
  // With two logs or more: each log fitted alone by equation error and its values tested
  // against the others' (log_consistency.h), a warning where they disagree.
  bool log_consistency = true;

  // Throws InputError naming the field at fault (IdentifyOptions::output.segment_s, ...).
  void validate() const;
};

// One start of the output-error fit and where it ended.
struct OutputStart {
  std::string from;            // "equation error" or "prior"
  std::vector<double> start, values;
  double cost = 0.0;  // FitResult::common_cost: the same weights for every start
  bool converged = false;
};

struct IdentifyResult {
  BipedModel prior;       // the model given
  BipedModel calibrated;  // fitted values where the data determine them, prior elsewhere
  ParameterSet params;
  std::vector<double> prior_values;
  bool has_equation = false, has_output = false;
  FitResult equation, output;
  std::vector<OutputStart> starts;           // output error: the starts tried
  std::vector<ParameterEstimate> estimates;  // of the final method, in --fit order
  // The covariance of the estimates with an interval (their paths, the parameters' units).
  std::vector<std::string> covariance_paths;
  std::vector<std::vector<double>> covariance;
  Validation validation;
  std::vector<std::string> warnings;
  std::vector<std::string> log_notes;        // per log: rows, noise, outliers, rates used
  OutputErrorOptions output_options;         // as used (the plots re-simulate segments)
  FitResult validation_fit;                  // segment states behind `validation`
  LogConsistency consistency;                // do the logs agree (IdentifyOptions::log_consistency)

  const FitResult& final() const { return has_output ? output : equation; }
};

IdentifyResult identify(const BipedModel& model, const std::vector<PreparedLog>& logs,
                        const IdentifyOptions& options);

// Held-out check: how well each model predicts the measured torques of logs it was not
// fitted on (inverse dynamics on the smoothed motion, the same code and samples for
// every model). RMSE per joint against the kernel-filtered torque and the raw column.
struct HoldoutRow {
  std::string model;  // a label ("calibrated", "prior", a file name)
  double rmse[2] = {0, 0}, raw_rmse[2] = {0, 0};
  double rmse_both = 0.0, raw_rmse_both = 0.0;  // over both joints' samples
  size_t samples = 0;
};
std::vector<HoldoutRow> holdout(const std::vector<std::pair<std::string, BipedModel>>& models,
                                const std::vector<PreparedLog>& logs);

}  // namespace biped::identify
