// fuzz-links: biped_io
// libFuzzer target: the CSV reader must either parse or throw InputError, never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "biped/io/csv.h"
#include "biped/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    auto t = biped::io::CsvTable::parse(text, "fuzz.csv");
    for (const auto& n : t.names()) (void)t.column(n);
  } catch (const biped::InputError&) {
  }
  return 0;
}
