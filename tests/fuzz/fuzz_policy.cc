// fuzz-links: biped_learn
// libFuzzer target: a policy file must decode or be refused with InputError (bad
// magic, version, checksum, truncation, inconsistent layout), never crash.
#include <cstddef>
#include <cstdint>
#include <string>

#include "biped/core/error.h"
#include "biped/learn/q_table.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    biped::learn::Policy p = biped::learn::decodePolicy(bytes, "fuzz.qtable");
    (void)biped::learn::encodePolicy(p);
  } catch (const biped::InputError&) {
  }
  return 0;
}
