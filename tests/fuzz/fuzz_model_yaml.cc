// fuzz-links: biped_model
// libFuzzer target: the model reader must either load a valid model or throw
// InputError, never crash; what it loads must survive its own writer.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "biped/core/error.h"
#include "biped/model/model_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    biped::BipedModel m = biped::parseModel(text, "fuzz.yaml");
    biped::BipedModel back = biped::parseModel(biped::modelToYaml(m), "back.yaml");
    if (!biped::differingFields(m, back).empty()) std::abort();  // writer/reader disagree
  } catch (const biped::InputError&) {
  }
  return 0;
}
