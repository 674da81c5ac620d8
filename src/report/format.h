#pragma once
// Conventions shared by the report's writers (plots, pictures, the HTML page): how a
// number is printed, how a missing value reads, the series colours.
#include <cstdio>
#include <string>

namespace biped::report {

// A value that is absent, null or not finite, wherever the report shows one (tables,
// bar labels, key/value rows): one spelling everywhere.
inline constexpr const char* kMissing = "n/a";

// Series colours in order (matplotlib's first six): theta1/shank blue, theta2/trunk red.
inline constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

// `v` with `digits` decimals ("%.*f"): coordinates and labels in SVG.
inline std::string fixed(double v, int digits = 2) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

// `v` with `significant` significant digits ("%.*g"): numbers in tables and subtitles.
inline std::string general(double v, int significant = 6) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", significant, v);
  return b;
}

}  // namespace biped::report
