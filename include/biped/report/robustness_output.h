#pragma once
// The output layer of the robustness benchmark (scenario/robustness.h): the markdown
// table (categories × controllers), the long CSV of scores, the per-level CSV, the JSON
// of scores, and SVGs (score bars; survival per level).
#include <string>
#include <vector>

#include "biped/scenario/robustness.h"

namespace biped::report {

std::string robustnessMarkdown(const std::vector<scenario::RobustnessResult>& results,
                               const scenario::RobustnessConfig& c);
// DIR/robustness.{md,csv,json,svg}, DIR/robustness_levels.{csv,svg}.
void writeRobustness(const std::string& dir, const std::vector<scenario::RobustnessResult>& results,
                     const scenario::RobustnessConfig& c, const std::string& base_scenario);

}  // namespace biped::report
