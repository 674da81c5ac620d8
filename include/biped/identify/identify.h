#pragma once
// The identification run behind `biped identify`: read and smooth the logs, fit the
// chosen parameters by equation error, output error or both (equation error first, its
// result starting the output-error fit), judge what the data resolve, and produce the
// calibrated model, identify.json, the printed table and the report folder.
#include <string>
#include <vector>

#include "biped/identify/equation_error.h"
#include "biped/identify/output_error.h"
#include "biped/io/json.h"

namespace biped::identify {

struct IdentifyOptions {
  std::string fit = "ankle.stiffness,ankle.damping,knee.stiffness,knee.damping";
  std::string method = "both";  // equation | output | both
  DifferentiatorOptions differentiator;
  FitOptions equation;
  OutputErrorOptions output;
};

struct IdentifyResult {
  BipedModel prior;       // the model given
  BipedModel calibrated;  // fitted values where the data resolve them, prior elsewhere
  ParameterSet params;
  std::vector<double> prior_values;
  bool has_equation = false, has_output = false;
  FitResult equation, output;
  std::vector<ParameterEstimate> estimates;  // of the final method
  std::vector<std::string> warnings;
  std::vector<std::string> log_notes;        // per log: rows, noise, outliers, rates used
  OutputErrorOptions output_options;         // as used (the plots re-simulate segments)

  const FitResult& final() const { return has_output ? output : equation; }
  io::Json toJson() const;
  std::string table() const;  // the parameters, as in identify.json (warnings apart)
};

IdentifyResult identify(const BipedModel& model, const std::vector<PreparedLog>& logs,
                        const IdentifyOptions& options);

// Held-out check: how well each model predicts the measured torques of logs it was not
// fitted on (inverse dynamics on the smoothed motion, the same code and samples for
// every model). RMSE per joint against the kernel-filtered torque and the raw column.
struct ValidationRow {
  std::string model;  // a label ("calibrated", "prior", a file name)
  double rmse[2] = {0, 0}, raw_rmse[2] = {0, 0};
  double rmse_both = 0.0, raw_rmse_both = 0.0;  // over both joints' samples
  size_t samples = 0;
};
std::vector<ValidationRow> validate(const std::vector<std::pair<std::string, BipedModel>>& models,
                                    const std::vector<PreparedLog>& logs);
io::Json validationJson(const std::vector<ValidationRow>& rows, const std::vector<std::string>& logs);
std::string validationTable(const std::vector<ValidationRow>& rows);

// identify.json, ceres_summary.txt and SVG plots (torque_fit.svg, torque_residuals.svg,
// and angle_fit.svg after an output-error fit) of the first log, in `dir`.
void writeReport(const IdentifyResult& r, const std::vector<PreparedLog>& logs, const std::string& dir,
                 const io::Json& extra = io::Json());

}  // namespace biped::identify
