#pragma once
// Do the logs agree? Each log fitted alone by equation error (identify passes the joint
// fit's joint terms with its priors and options, the links held at its values), and for
// every parameter a test of whether the logs' values differ by more than their standard
// errors allow (Cochran's Q against its χ² limit). Where they do, the joint fit's
// interval holds for these logs, not for a new run: the between-log spread
// (DerSimonian–Laird) widens it into the interval a new log's value should fall in. A
// robot whose friction changes from run to run is the case this is for.
#include <string>
#include <vector>

#include "biped/identify/equation_error.h"
#include "biped/identify/uncertainty.h"

namespace biped::identify {

// One parameter across the logs.
struct ParameterSpread {
  std::string path;
  std::vector<double> values;      // per log, fitted on it alone (NaN: not determined)
  std::vector<double> std_errors;  // per log (NaN: not determined)
  // Per log: whether it enters the test (has a standard error, not on a bound).
  std::vector<bool> used;
  // Cochran's Q: Σ (x_i − x̄)² / se_i² over the used logs, x̄ their inverse-variance mean.
  double q = 0.0;
  int dof = 0;            // used logs − 1 (0: not tested)
  double q_limit = 0.0;   // its χ² 99 % quantile
  bool consistent = true;  // q ≤ q_limit (true when not tested)
  double between_sd = 0.0;  // the spread between logs beyond their errors, the parameter's units
  // 95 % interval for a new log: the joint fit's value ± 1.96 √(its σ² + between_sd²).
  double new_log_lo = 0.0, new_log_hi = 0.0;
};

struct LogConsistency {
  bool done = false;              // at least two logs
  std::vector<std::string> logs;  // their sources, in order
  std::vector<ParameterSpread> params;  // the joint fit's estimates with an interval
  double level = 0.01;            // the test's size, per parameter
  std::vector<std::string> notes;  // logs that could not be fitted alone, and why
};

// Fits `ps` on each log alone from `start`, and tests each of `joint` (the joint fit's
// estimates, any order) that ps holds and that has a standard error.
LogConsistency logConsistency(const BipedModel& model, const ParameterSet& ps,
                              const std::vector<PreparedLog>& logs, const std::vector<double>& start,
                              const std::vector<ParameterEstimate>& joint, const FitOptions& options);

// The warning for the parameters whose logs disagree ("" when none does).
std::string consistencyWarning(const LogConsistency& c);

}  // namespace biped::identify
