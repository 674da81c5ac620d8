#pragma once
// The output layer of `biped reproduce-paper` (learn/reproduce.h): DIR/results.csv
// (columns in docs/formats.md), results.md, README.md (the table and the physics of why
// the paper's setting fails, computed from the model), phase portraits (paper Fig. 4
// and 5) of every row's best run and side by side per mass, and the trained policies.
#include <string>
#include <vector>

#include "biped/learn/reproduce.h"

namespace biped::report {

std::string paperResultsCsv(const std::vector<learn::ReproduceRow>& rows);
std::string paperResultsMarkdown(const std::vector<learn::ReproduceRow>& rows);
std::string paperReadme(const learn::PaperReproduction& r, const learn::ReproduceOptions& o);
void writePaperReproduction(const std::string& dir, const learn::PaperReproduction& r,
                            const learn::ReproduceOptions& o);

}  // namespace biped::report
