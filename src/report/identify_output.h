#pragma once
// The output layer of identification: an IdentifyResult (identify/identify.h) as the
// printed table, the held-out comparison, and the report folder (identify.json by
// identify/result.h's writer, the Ceres summary, the plots: torque fit and residuals,
// angle fit, residual tests).
#include <string>
#include <vector>

#include "biped/identify/identify.h"
#include "biped/identify/result.h"
#include "biped/identify/score.h"

namespace biped::report {

std::string identifyTable(const identify::IdentifyResult& r);
std::string validationSummary(const identify::Validation& v);  // one line per test

// The held-out comparison (`biped identify --holdout`): both scores per model.
std::string holdoutTable(const std::vector<identify::HoldoutScore>& rows);

// DIR/identify.json (`result`: identify::resultOf(r), with settings or held-out scores
// where asked), DIR/ceres_summary.txt and the plots torque_fit.svg,
// torque_residuals.svg, angle_fit.svg (after output error) of the first 5 s of the
// first log and validation.svg (residual auto- and cross-correlation with their
// bands), each written atomically.
void writeIdentifyReport(const identify::IdentifyResult& r, const identify::Result& result,
                         const std::vector<identify::PreparedLog>& logs, const std::string& dir);

}  // namespace biped::report
