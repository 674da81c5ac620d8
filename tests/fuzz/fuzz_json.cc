// fuzz-links: biped_io
// libFuzzer target: the JSON reader (identify.json for --uncertainty, sweep cells) must
// either parse or throw InputError, never crash; what it parses must survive its own
// writer (parse(dump(v)) dumps to the same text).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "biped/core/error.h"
#include "biped/io/json.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const biped::io::Json v = biped::io::Json::parse(text, "fuzz.json");
    const std::string once = v.dump(2);
    const std::string twice = biped::io::Json::parse(once, "back.json").dump(2);
    if (once != twice) std::abort();  // writer and reader disagree
  } catch (const biped::InputError&) {
  }
  return 0;
}
