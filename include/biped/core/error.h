#pragma once
// Error types shared by every layer. Each carries one line a user can act on.
#include <stdexcept>
#include <string>

namespace biped {

// Bad input: a file, row, key or value the user supplied. The message names the
// file and the row or key at fault ("model.yaml:12: key 'ankle.mass': ...").
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A simulation that cannot go on (NaN/Inf state, integrator failure).
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace biped
