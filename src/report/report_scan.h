#pragma once
// The report's view of an output directory (html_report.cc): its directories as
// sections, each with its files and what kind of output it holds, without following
// symbolic links out of it.
#include <filesystem>
#include <string>
#include <vector>

#include "biped/report/html_report.h"

namespace biped::report::html {

// One directory's files, what kind of output it holds (which sets the section order:
// logs, identification, training, scenarios, robustness, then the rest), and the
// symbolic links in it that were not followed.
struct Section {
  std::filesystem::path dir;
  std::vector<std::filesystem::path> files;  // regular files (or links to files inside the root)
  std::vector<std::string> skipped;          // names of links not followed, with the reason
  int priority = 9;
  std::string kind = "outputs";
};

struct Scan {
  std::vector<Section> sections;  // the root first, then sorted by kind and path
  std::vector<SkippedLink> skipped;
};

// Every directory under `dir` (the report file `out` left out), paths as the user named them.
Scan scanDirectory(const std::filesystem::path& dir, const std::filesystem::path& out);

// The section has a file of this name.
bool hasFile(const Section& s, const char* name);
// A CSV in the trajectory columns (docs/formats.md; a trajectory or a recorded log): its header has
// time, theta1, theta2, omega1, omega2. Reads only up to the header.
bool isTrajectoryCsv(const std::filesystem::path& p);
// Files whose own page could run scripts when opened: listed by name, never linked.
bool activeType(const std::filesystem::path& p);

}  // namespace biped::report::html
