#pragma once
// Conventions shared by the report's writers (plots, pictures, the HTML page): how a
// number is printed, how a missing value reads, the series colours.
#include <string>

#include "biped/io/format.h"

namespace biped::report {

// The missing-value text: io::kMissing ("n/a"), one spelling everywhere.
inline constexpr const char* kMissing = io::kMissing;

// Series colours in order (matplotlib's first six): theta1/shank blue, theta2/trunk red.
inline constexpr const char* kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

// Numbers for SVG coordinates and labels, tables and subtitles (io/format.h).
inline std::string fixed(double v, int digits = 2) { return io::formatFixed(v, digits); }
inline std::string general(double v, int significant = 6) { return io::formatGeneral(v, significant); }

}  // namespace biped::report
