// fuzz-links: biped_scenario
// libFuzzer target: a scenario file must load or be refused with InputError, never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "biped/core/error.h"
#include "biped/scenario/scenario_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)biped::scenario::parseScenario(text, "fuzz.yaml");
  } catch (const biped::InputError&) {
  }
  return 0;
}
