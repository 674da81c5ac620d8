#pragma once
// The reader of a training config's `randomize:` section (learn/randomize.h), for
// the training-config reader. Internal: it takes the schema-checked YAML reader.
#include "biped/learn/randomize.h"
#include "io/yaml_fields.h"

namespace biped::learn {

// Keys absent in `r` keep the value of `base` (a `model:` map replaces base's list).
// Errors name the file, line and key.
RandomizeSpec readRandomize(io::FieldReader r, const RandomizeSpec& base);

}  // namespace biped::learn
