#pragma once
// The `transitions:` list of a phase section, read the same way for model files and
// scenario files: each transition starts at or after the end of the one before and
// goes to the other support phase (phases alternate), so the mass never jumps.
#include <vector>

#include "biped/model/biped_model.h"
#include "io/yaml_fields.h"

namespace biped {

// Reads every element of `list`; throws InputError naming the element's file, line and
// key (through its FieldReader) on overlap or a non-alternating phase.
std::vector<PhaseTransition> readTransitions(std::vector<io::FieldReader>& list, bool start_in_single);

}  // namespace biped
