#pragma once
// How numbers read in text meant for people (tables, messages, Markdown, SVG labels)
// and how a missing value reads there. Machine outputs use io::formatDouble (shortest
// round trip, io/csv.h) and write a missing value as an empty CSV cell or JSON null.
#include <cmath>
#include <cstdio>
#include <string>

namespace biped::io {

// A value that is absent, null or not finite, wherever people read one.
inline constexpr const char* kMissing = "n/a";

// `v` with `digits` decimals ("%.*f"); kMissing when not finite.
inline std::string formatFixed(double v, int digits = 3) {
  if (!std::isfinite(v)) return kMissing;
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// `v` with `significant` significant digits ("%.*g"); kMissing when not finite.
inline std::string formatGeneral(double v, int significant = 6) {
  if (!std::isfinite(v)) return kMissing;
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", significant, v);
  return b;
}

}  // namespace biped::io
