#pragma once
// The model file (docs/formats.md, "Model file"): reading with validation and --set overrides,
// and writing back in the same schema (the identification writes calibrated models).
#include <string>
#include <vector>

#include "biped/model/biped_model.h"

namespace biped {

// Loads and validates a model file; `overrides` are --set PATH=VALUE strings applied
// before validation. Throws InputError naming the file, line and key at fault.
BipedModel loadModel(const std::string& path, const std::vector<std::string>& overrides = {});
BipedModel parseModel(const std::string& text, const std::string& source,
                      const std::vector<std::string>& overrides = {});

// Canonical YAML text (same schema, every field written, with units in comments).
std::string modelToYaml(const BipedModel& m, const std::string& header_comment = "");
void writeModel(const std::string& path, const BipedModel& m,
                const std::string& header_comment = "");

// Whether a dotted path names something in a model file (its first key is one of the
// file's top-level keys: gravity, control_dt, shank, trunk, ankle, knee, phase).
bool isModelPath(const std::string& dotted_path);

const char* profileName(RampProfile p);
RampProfile parseProfile(const std::string& name);  // inverse of profileName
const char* scheduleName(ScheduleKind k);

}  // namespace biped
