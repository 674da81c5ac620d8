#pragma once
// The output layer of identification: an IdentifyResult (identify/identify.h) as
// identify.json (the parameters first, then the covariance, the model validation, the
// output-error starts, warnings; keys in docs/formats.md), the printed table, the
// held-out comparison, and the report folder's plots (torque fit and residuals, angle
// fit, residual tests).
#include <string>
#include <vector>

#include "biped/identify/identify.h"
#include "biped/identify/score.h"
#include "biped/io/json.h"

namespace biped::report {

io::Json identifyJson(const identify::IdentifyResult& r);
std::string identifyTable(const identify::IdentifyResult& r);
io::Json validationJson(const identify::Validation& v);
std::string validationSummary(const identify::Validation& v);  // one line per test

// The held-out comparison (`biped identify --holdout`): both scores per model.
io::Json holdoutJson(const std::vector<identify::HoldoutScore>& rows, const std::vector<std::string>& logs);
std::string holdoutTable(const std::vector<identify::HoldoutScore>& rows);

// DIR/identify.json (with `extra`'s keys added), DIR/ceres_summary.txt and the plots
// torque_fit.svg, torque_residuals.svg, angle_fit.svg (after output error) of the first
// 5 s of the first log and validation.svg (residual auto- and cross-correlation with
// their bands), each written atomically.
void writeIdentifyReport(const identify::IdentifyResult& r, const std::vector<identify::PreparedLog>& logs,
                         const std::string& dir, const io::Json& extra = io::Json());

}  // namespace biped::report
