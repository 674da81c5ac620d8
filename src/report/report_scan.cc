#include "report/report_scan.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>

namespace biped::report::html {

namespace fs = std::filesystem;

// A CSV in the trajectory columns (docs/formats.md, motion logs; a trajectory or a recorded log): its header has
// time, theta1, theta2, omega1, omega2. Reads only up to the header.
bool hasFile(const Section& s, const char* name) {
  for (auto& f : s.files)
    if (f.filename() == name) return true;
  return false;
}

bool isTrajectoryCsv(const fs::path& p) {
  if (p.extension() != ".csv") return false;
  std::ifstream in(p);
  std::string line;
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') break;
  std::vector<std::string> names;
  std::stringstream ss(line);
  std::string c;
  while (std::getline(ss, c, ',')) {
    while (!c.empty() && (c.back() == '\r' || c.back() == ' ')) c.pop_back();
    names.push_back(c);
  }
  for (const char* need : {"time", "theta1", "theta2", "omega1", "omega2"})
    if (std::find(names.begin(), names.end(), need) == names.end()) return false;
  return true;
}

// Files whose own page could run scripts when opened: listed by name, never linked.
bool activeType(const fs::path& p) {
  std::string e = p.extension().string();
  for (auto& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* a : {".html", ".htm", ".xhtml", ".xht", ".shtml", ".svg", ".svgz", ".xml", ".xsl",
                        ".xslt", ".mht", ".mhtml", ".pdf"})
    if (e == a) return true;
  return false;
}

namespace {

// `p` lies inside `root` (both canonical).
bool inside(const fs::path& p, const fs::path& root) {
  auto [a, b] = std::mismatch(root.begin(), root.end(), p.begin(), p.end());
  return a == root.end();
}

void classify(Section& s) {
  auto set = [&](int p, const char* k) { s.priority = p; s.kind = k; };
  if (hasFile(s, "identify.json")) set(1, "identification");
  else if (hasFile(s, "progress.csv") || hasFile(s, "policy.qtable")) set(2, "training");
  else if (hasFile(s, "metrics.json")) set(3, "scenario");
  else if (hasFile(s, "robustness.csv")) set(4, "robustness");
  else if (hasFile(s, "results.csv")) set(5, "paper reproduction");
  else if (std::any_of(s.files.begin(), s.files.end(), isTrajectoryCsv)) set(0, "recorded log / trajectory");
}

// Walks `dir` (below canonical `root`) without following a symbolic link to a directory,
// or to a file outside `root`; hidden names and the report itself are left out.
void walk(const fs::path& dir, const fs::path& root, const fs::path& out_canon, Scan& scan) {
  Section sec;
  sec.dir = dir;
  std::vector<fs::path> subdirs;
  std::error_code ec;
  std::vector<fs::directory_entry> entries;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec))
    entries.push_back(*it);
  std::sort(entries.begin(), entries.end(),
            [](const fs::directory_entry& a, const fs::directory_entry& b) { return a.path() < b.path(); });
  for (const auto& e : entries) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.') continue;
    const fs::file_status st = e.symlink_status(ec);
    if (fs::is_symlink(st)) {
      const fs::path target = fs::canonical(e.path(), ec);
      std::string why;
      if (ec) why = "dangling";
      else if (!inside(target, root)) why = "points outside the directory";
      else if (fs::is_directory(target)) why = "link to a directory (not followed; its files are reported where they are)";
      else if (!fs::is_regular_file(target)) why = "not a regular file";
      if (!why.empty()) {
        scan.skipped.push_back({e.path().string(), ec ? std::string() : target.string(), why});
        sec.skipped.push_back(name + " (symbolic link: " + why + ")");
        continue;
      }
      if (target != out_canon) sec.files.push_back(e.path());
    } else if (fs::is_directory(st)) {
      subdirs.push_back(e.path());
    } else if (fs::is_regular_file(st)) {
      if (fs::weakly_canonical(e.path(), ec) != out_canon) sec.files.push_back(e.path());
    }
  }
  classify(sec);
  scan.sections.push_back(std::move(sec));
  for (auto& d : subdirs) walk(d, root, out_canon, scan);
}

}  // namespace

Scan scanDirectory(const fs::path& dir, const fs::path& out) {
  Scan scan;
  std::error_code ec;
  const fs::path root = fs::canonical(dir, ec);
  walk(root, root, fs::weakly_canonical(out, ec), scan);
  // Section paths as the user named them.
  for (auto& s : scan.sections) {
    const fs::path rel = s.dir.lexically_relative(root);
    s.dir = rel == "." ? dir : dir / rel;
    for (auto& f : s.files) f = s.dir / f.filename();
  }
  for (auto& l : scan.skipped) l.path = (dir / fs::path(l.path).lexically_relative(root)).string();
  std::stable_sort(scan.sections.begin() + 1, scan.sections.end(), [](const Section& a, const Section& b) {
    return a.priority != b.priority ? a.priority < b.priority : a.dir < b.dir;
  });
  return scan;
}

}  // namespace biped::report::html
