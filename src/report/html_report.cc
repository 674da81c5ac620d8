// The HTML report: a page builder (HtmlReport) and buildReport, which gathers an output
// directory into one static page. The page is meant to be mailed, so nothing found in the
// directory can bring a script into it: a Content-Security-Policy forbids scripts and
// network loads, SVG the project did not draw is shown as an image, every text is
// escaped, and symbolic links out of the directory are not followed.
#include "biped/report/html_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/error.h"
#include "biped/io/json.h"
#include "biped/model/model_yaml.h"
#include "biped/report/plots.h"
#include "biped/report/svg_plot.h"
#include "report/format.h"
#include "report/svg_safety.h"

namespace biped::report {

namespace fs = std::filesystem;

namespace {

const char* kStyle = R"(body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{border-bottom:2px solid #444;padding-bottom:.2em}h2{border-bottom:1px solid #bbb;margin-top:2em}
table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;font-size:13px}
th{background:#f0f0f0}td.n{text-align:right;font-family:monospace}figure{margin:1em 0;display:inline-block;vertical-align:top}
figcaption{font-size:12px;color:#555}pre{background:#f7f7f7;padding:.6em;overflow-x:auto;font-size:12px}
figure.half svg,figure.half img{width:520px}.toc{font-size:14px}.note{color:#666;font-size:13px}
svg,figure img{max-width:100%;height:auto})";

// Scripts, frames, plugins, fonts, fetches and every network load are forbidden; the page
// needs its own <style> and data: images (SVG files not drawn by biped), nothing else.
const char* kCsp =
    "default-src 'none'; style-src 'unsafe-inline'; img-src data:; base-uri 'none'; form-action 'none'";

// Files larger than this are linked, not read into the page.
constexpr uintmax_t kMaxInlineBytes = 8u << 20;

std::string esc(const std::string& s) { return escapeXml(s); }

bool looksNumeric(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

// A JSON value as one table cell; null and non-finite numbers are kMissing.
std::string jsonText(const io::Json& j) {
  switch (j.type()) {
    case io::Json::Type::kNull: return kMissing;
    case io::Json::Type::kBool: return j.boolean() ? "true" : "false";
    case io::Json::Type::kNumber: return std::isfinite(j.number()) ? general(j.number(), 6) : kMissing;
    case io::Json::Type::kString: return j.string();
    case io::Json::Type::kArray: {
      bool scalars = true;
      for (size_t i = 0; i < j.size(); ++i)
        if (j[i].isArray() || j[i].isObject()) scalars = false;
      if (!scalars) return "(" + std::to_string(j.size()) + " entries)";
      std::string s = "[";
      for (size_t i = 0; i < j.size(); ++i) s += (i ? ", " : "") + jsonText(j[i]);
      return s + "]";
    }
    case io::Json::Type::kObject: return "{...}";
  }
  return "";
}

void flatten(const io::Json& j, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>& out) {
  if (j.isObject()) {
    for (const auto& [k, v] : j.items()) flatten(v, prefix.empty() ? k : prefix + "." + k, out);
  } else {
    out.emplace_back(prefix, jsonText(j));
  }
}

// `code` spans of an already escaped line.
std::string inlineCode(const std::string& escaped) {
  std::string o;
  bool open = false;
  for (char c : escaped) {
    if (c == '`') {
      o += open ? "</code>" : "<code>";
      open = !open;
    } else {
      o += c;
    }
  }
  if (open) o += "</code>";
  return o;
}

// Markdown subset: '#' headings, '|' tables, '- ' lists, `code`, paragraphs of
// consecutive lines. Every piece of text is escaped; links and HTML stay text.
std::string markdownHtml(const std::string& text) {
  std::ostringstream o;
  std::istringstream in(text);
  std::string line, para;
  bool in_table = false, header = true, in_list = false;
  auto cellsOf = [](const std::string& l) {
    std::vector<std::string> cells;
    std::string t = l;
    if (!t.empty() && t.front() == '|') t.erase(0, 1);
    if (!t.empty() && t.back() == '|') t.pop_back();
    std::stringstream ss(t);
    std::string c;
    while (std::getline(ss, c, '|')) {
      const size_t a = c.find_first_not_of(' '), b = c.find_last_not_of(' ');
      cells.push_back(a == std::string::npos ? "" : c.substr(a, b - a + 1));
    }
    return cells;
  };
  auto flushPara = [&] {
    if (!para.empty()) o << "<p>" << inlineCode(esc(para)) << "</p>\n";
    para.clear();
  };
  auto closeBlocks = [&] {
    flushPara();
    if (in_table) { o << "</table>\n"; in_table = false; }
    if (in_list) { o << "</ul>\n"; in_list = false; }
  };
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const size_t first = line.find_first_not_of(' ');
    const std::string body = first == std::string::npos ? "" : line.substr(first);
    if (!body.empty() && body[0] == '|') {
      const auto cells = cellsOf(body);
      if (!in_table) { closeBlocks(); o << "<table>\n"; in_table = true; header = true; }
      if (std::all_of(cells.begin(), cells.end(), [](const std::string& c) {
            return !c.empty() && c.find_first_not_of("-: ") == std::string::npos;
          }))
        continue;
      o << "<tr>";
      for (auto& c : cells) {
        std::string cell = c;
        const bool bold = cell.size() > 4 && cell.rfind("**", 0) == 0 && cell.substr(cell.size() - 2) == "**";
        if (bold) cell = cell.substr(2, cell.size() - 4);
        o << (header ? "<th>" : looksNumeric(cell) || (!cell.empty() && std::isdigit(static_cast<unsigned char>(cell[0])))
                                    ? "<td class=\"n\">" : "<td>")
          << (bold ? "<b>" : "") << inlineCode(esc(cell)) << (bold ? "</b>" : "")
          << (header ? "</th>" : "</td>");
      }
      o << "</tr>\n";
      header = false;
      continue;
    }
    if (body.rfind("- ", 0) == 0) {
      if (!in_list) { closeBlocks(); o << "<ul>\n"; in_list = true; }
      o << "<li>" << inlineCode(esc(body.substr(2))) << "</li>\n";
      continue;
    }
    if (body.empty()) { closeBlocks(); continue; }
    size_t h = 0;
    while (h < body.size() && body[h] == '#') ++h;
    if (h > 0) {
      closeBlocks();
      o << "<h4>" << esc(body.substr(std::min(body.size(), h + 1))) << "</h4>\n";
      continue;
    }
    if (in_table || in_list) closeBlocks();
    para += (para.empty() ? "" : " ") + body;
  }
  closeBlocks();
  return o.str();
}

int svgOrder(const std::string& name) {
  static const std::vector<std::string> first = {"phase_theta1.svg", "phase_theta2.svg",
                                                 "time_series.svg", "learning_curve.svg"};
  auto it = std::find(first.begin(), first.end(), name);
  return it == first.end() ? 100 : static_cast<int>(it - first.begin());
}

// A CSV in the trajectory columns (docs/formats.md, motion logs) (a trajectory or a recorded log): its header has
// time, theta1, theta2, omega1, omega2. Reads only up to the header.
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

// A relative path as an href: every byte outside [A-Za-z0-9._~/-] percent-encoded, so no
// file name can become a URL scheme (javascript:) or break out of the attribute.
std::string hrefOf(const std::string& rel) {
  static const char* hex = "0123456789ABCDEF";
  std::string o;
  for (unsigned char c : rel) {
    if (std::isalnum(c) || c == '.' || c == '_' || c == '~' || c == '/' || c == '-') {
      o += static_cast<char>(c);
    } else {
      o += '%';
      o += hex[c >> 4];
      o += hex[c & 15];
    }
  }
  return o;
}

// ---- Scanning the directory -------------------------------------------------------

// `p` lies inside `root` (both canonical).
bool inside(const fs::path& p, const fs::path& root) {
  auto [a, b] = std::mismatch(root.begin(), root.end(), p.begin(), p.end());
  return a == root.end();
}

// One directory's files, what kind of output it holds (which sets the section order:
// logs, identification, training, scenarios, robustness, then the rest), and the
// symbolic links in it that were not followed.
struct Section {
  fs::path dir;
  std::vector<fs::path> files;         // regular files (or links to files inside the root)
  std::vector<std::string> skipped;    // names of links not followed, with the reason
  int priority = 9;
  std::string kind = "outputs";
};

struct Scan {
  std::vector<Section> sections;  // the root first, then sorted by kind and path
  std::vector<SkippedLink> skipped;
};

bool hasFile(const Section& s, const char* name) {
  for (auto& f : s.files)
    if (f.filename() == name) return true;
  return false;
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

// ---- One section of the page ------------------------------------------------------

// Builds one directory's part of the page from its files.
class SectionBuilder {
 public:
  SectionBuilder(const Section& sec, const fs::path& root, const fs::path& out_dir, ReportSummary& sum)
      : sec_(sec), out_dir_(out_dir), sum_(sum), part_("") {
    rel_ = sec.dir == root ? std::string(".") : fs::relative(sec.dir, root).string();
  }

  // Appends the section to `page` if it has anything to show.
  void build(HtmlReport& page, const fs::path& root) {
    if (sec_.files.empty() && sec_.skipped.empty()) return;
    numbers();
    texts();
    figures();
    fileList();
    if (!content_) return;
    const bool overview = sec_.dir == root && hasFile(sec_, "README.md");
    page.heading(overview ? std::string("overview") : sec_.kind + ": " + rel_, 2);
    page.rawHtml(part_.body());
    ++sum_.sections;
  }

 private:
  static std::string name(const fs::path& p) { return p.filename().string(); }

  std::string link(const fs::path& p) const {
    std::error_code ec;
    return "<a href=\"" + hrefOf(fs::relative(p, out_dir_, ec).string()) + "\">" + esc(name(p)) + "</a>";
  }

  // The file's text, or "" with a note when it is too large or unreadable.
  bool readSmall(const fs::path& f, std::string& text) {
    std::error_code ec;
    const auto bytes = fs::file_size(f, ec);
    if (ec || bytes > kMaxInlineBytes) {
      note(name(f) + ": not shown (" + (ec ? "unreadable" : std::to_string(bytes) + " bytes") + ")");
      return false;
    }
    text = io::readFile(f.string());
    return true;
  }

  void note(const std::string& text) {
    part_.rawHtml("<p class=\"note\">" + esc(text) + "</p>\n");
    content_ = true;
  }

  // Each file's handler runs alone: a malformed file is a note, not a failed report.
  template <typename F>
  void guarded(const fs::path& f, const char* what, F&& fn) {
    try {
      fn();
    } catch (const InputError& e) {
      note(std::string(what) + " " + name(f) + ": " + e.what());
    }
  }

  // Each file with extension `ext` that is small enough, read and handed to `fn` alone.
  template <typename F>
  void eachText(const char* ext, F&& fn) {
    for (auto& f : sec_.files) {
      if (f.extension() != ext) continue;
      guarded(f, "could not read", [&] {
        std::string text;
        if (!readSmall(f, text)) return;
        fn(f, text);
        content_ = true;
      });
    }
  }

  // identify.json as a parameter table; every other JSON flattened to key/value rows.
  void numbers() {
    eachText(".json", [&](const fs::path& f, const std::string& text) {
      const io::Json j = io::Json::parse(text, f.string());
      if (name(f) == "identify.json") identifyTable(f, j);
      else jsonTable(f, j);
    });
  }

  void identifyTable(const fs::path& f, const io::Json& j) {
    if (j.isObject() && j.has("parameters") && j["parameters"].isObject()) {
      std::vector<std::vector<std::string>> rows;
      for (auto& kv : j["parameters"].items()) {
        // Not a structured binding: clang 14 (the fuzz build) cannot capture one.
        const std::string& k = kv.first;
        const io::Json& v = kv.second;
        auto get = [&](const char* key) { return v.isObject() && v.has(key) ? jsonText(v[key]) : kMissing; };
        rows.push_back({k, get("value"), get("std_error"), get("ci95")});
      }
      part_.rawHtml("<h4>Identified parameters (" + link(f) + ")</h4>\n");
      part_.table({"parameter", "value", "std. error", "95 % interval"}, rows);
      ++sum_.tables;
    }
    std::vector<std::pair<std::string, std::string>> rest;
    if (j.isObject())
      for (auto& [k, v] : j.items())
        if (k != "parameters") rest.emplace_back(k, jsonText(v));
    if (!rest.empty()) part_.keyValues(rest);
  }

  void jsonTable(const fs::path& f, const io::Json& j) {
    std::vector<std::pair<std::string, std::string>> rows;
    std::vector<std::pair<std::string, std::string>> all;
    flatten(j, "", all);
    for (auto& kv : all)
      if (kv.first.rfind("per_run", 0) != 0) rows.push_back(kv);
    part_.rawHtml("<h4>" + link(f) + "</h4>\n");
    part_.keyValues(rows);
    ++sum_.tables;
  }

  // Markdown files (summaries, the tables of robustness.md and results.md), escaped.
  void texts() {
    eachText(".md", [&](const fs::path& f, const std::string& text) {
      part_.rawHtml("<h4>" + link(f) + "</h4>\n" + markdownHtml(text));
    });
  }

  // Pictures: the biped itself for every trajectory, curves drawn from data files where
  // the directory has no picture of them, then the directory's SVGs, phase portraits first.
  void figures() {
    const bool has_phase = hasFile(sec_, "phase_theta1.svg");
    std::vector<fs::path> trajectories;
    for (auto& f : sec_.files)
      if (isTrajectoryCsv(f)) trajectories.push_back(f);
    for (auto& f : trajectories)
      guarded(f, "could not plot", [&] {
        const auto d = TrajectoryData::fromCsv(io::CsvTable::read(f.string()));
        const BipedGeometry g = geometry();
        figure(bipedFigureSvg(d, g, rel_ + "/" + name(f)), "from " + name(f) + "; " + g.source);
        if (has_phase) return;
        figure(phasePortrait(d, 1, rel_ + "/" + name(f)).str(), "from " + name(f), true);
        figure(phasePortrait(d, 2, rel_ + "/" + name(f)).str(), "from " + name(f), true);
        figure(timeSeriesSvg(d, rel_ + "/" + name(f)), "from " + name(f));
      });
    for (auto& f : sec_.files)
      if (name(f) == "progress.csv" && !hasFile(sec_, "learning_curve.svg"))
        guarded(f, "could not plot", [&] {
          figure(learningCurveSvg(io::CsvTable::read(f.string()), rel_), "learning curves from progress.csv");
        });
    for (auto& f : sec_.files)
      if (name(f) == "checks.csv")
        guarded(f, "could not plot", [&] {
          figure(validationCurveSvg(io::CsvTable::read(f.string()), rel_),
                 "validation curves from checks.csv (greedy checks on the training plant)");
        });
    std::vector<fs::path> svgs;
    for (auto& f : sec_.files)
      if (f.extension() == ".svg") svgs.push_back(f);
    std::stable_sort(svgs.begin(), svgs.end(), [](const fs::path& a, const fs::path& b) {
      return svgOrder(a.filename().string()) < svgOrder(b.filename().string());
    });
    for (auto& f : svgs)
      guarded(f, "could not show", [&] {
        std::string text;
        if (readSmall(f, text)) figure(text, name(f), name(f).rfind("phase_", 0) == 0);
      });
  }

  void figure(const std::string& svg, const std::string& caption, bool half = false) {
    part_.svg(svg, caption, half);
    ++sum_.figures;
    content_ = true;
  }

  // Link lengths for the biped picture: from a model.yaml beside the trajectory, else
  // the paper model's (0.2 m and 0.2 m).
  BipedGeometry geometry() const {
    BipedGeometry g;
    std::error_code ec;
    for (auto& f : sec_.files)
      if (name(f) == "model.yaml" && fs::file_size(f, ec) < 6000 && !ec) {
        try {
          const BipedModel m = loadModel(f.string());
          g.shank = m.shank.length;
          g.trunk = m.trunk.length;
          g.source = "link lengths from model.yaml";  // said in the caption
        } catch (const InputError&) {
        }
      }
    return g;
  }

  // Everything not shown above, linked (pages that could run scripts only named), small
  // YAML files (models, configs) shown folded, and the links that were not followed.
  void fileList() {
    std::vector<std::string> others;
    std::error_code ec;
    for (auto& f : sec_.files) {
      const std::string ext = f.extension().string();
      if (ext == ".svg" || ext == ".json" || ext == ".md" || name(f) == "report.html") continue;
      const auto bytes = fs::file_size(f, ec);
      const std::string size = " <span class=\"note\">(" + std::to_string(ec ? 0 : bytes) + " bytes)</span>";
      others.push_back((activeType(f) ? esc(name(f)) + " <span class=\"note\">(not linked)</span>" : link(f)) +
                       size);
    }
    if (!others.empty()) {
      std::string list = "<p class=\"note\">Files: ";
      for (size_t i = 0; i < others.size(); ++i) list += (i ? ", " : "") + others[i];
      part_.rawHtml(list + "</p>\n");
      content_ = true;
    }
    for (auto& f : sec_.files)
      if (f.extension() == ".yaml" && fs::file_size(f, ec) < 6000 && !ec)
        guarded(f, "could not read", [&] {
          part_.rawHtml("<details><summary>" + esc(name(f)) + "</summary><pre>" +
                        esc(io::readFile(f.string())) + "</pre></details>\n");
        });
    if (!sec_.skipped.empty()) {
      std::string list = "Not included: ";
      for (size_t i = 0; i < sec_.skipped.size(); ++i) list += (i ? "; " : "") + sec_.skipped[i];
      note(list);
    }
  }

  const Section& sec_;
  fs::path out_dir_;
  ReportSummary& sum_;
  HtmlReport part_;  // this section's body, appended to the page only if non-empty
  std::string rel_;
  bool content_ = false;
};

}  // namespace

std::vector<std::pair<std::string, std::string>> flattenJson(const std::string& text,
                                                             const std::string& source) {
  std::vector<std::pair<std::string, std::string>> out;
  flatten(io::Json::parse(text, source), "", out);
  return out;
}

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

HtmlReport& HtmlReport::heading(const std::string& text, int level, const std::string& anchor) {
  level = std::clamp(level, 2, 4);
  const std::string id = anchor.empty() ? "s" + std::to_string(toc_.size() + 1) : anchor;
  toc_.push_back({id, text, level});
  body_ += "<h" + std::to_string(level) + " id=\"" + esc(id) + "\">" + esc(text) + "</h" +
           std::to_string(level) + ">\n";
  return *this;
}

HtmlReport& HtmlReport::paragraph(const std::string& text) {
  body_ += "<p>" + esc(text) + "</p>\n";
  return *this;
}

HtmlReport& HtmlReport::rawHtml(const std::string& html) {
  body_ += html;
  return *this;
}

HtmlReport& HtmlReport::keyValues(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::vector<std::vector<std::string>> r;
  for (auto& [k, v] : rows) r.push_back({k, v});
  return table({"quantity", "value"}, r);
}

HtmlReport& HtmlReport::table(const std::vector<std::string>& header,
                              const std::vector<std::vector<std::string>>& rows) {
  std::ostringstream o;
  o << "<table>\n<tr>";
  for (auto& h : header) o << "<th>" << esc(h) << "</th>";
  o << "</tr>\n";
  for (auto& row : rows) {
    o << "<tr>";
    for (auto& c : row) o << (looksNumeric(c) ? "<td class=\"n\">" : "<td>") << esc(c) << "</td>";
    o << "</tr>\n";
  }
  o << "</table>\n";
  body_ += o.str();
  return *this;
}

HtmlReport& HtmlReport::svg(const std::string& svg_text, const std::string& caption, bool half) {
  body_ += half ? "<figure class=\"half\">\n" : "<figure>\n";
  const std::string why = whyNotInline(svg_text);
  if (why.empty()) body_ += stripXmlDeclaration(svg_text);
  else body_ += svgAsImage(svg_text, caption) + "\n";
  std::string cap = caption;
  if (!why.empty()) cap += (cap.empty() ? "" : " ") + std::string("(shown as an image: ") + why + ")";
  if (!cap.empty()) body_ += "<figcaption>" + esc(cap) + "</figcaption>\n";
  body_ += "</figure>\n";
  return *this;
}

HtmlReport& HtmlReport::preformatted(const std::string& text) {
  body_ += "<pre>" + esc(text) + "</pre>\n";
  return *this;
}

std::string HtmlReport::str() const {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    << "<meta http-equiv=\"Content-Security-Policy\" content=\"" << kCsp << "\">\n<title>" << esc(title_)
    << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>" << esc(title_) << "</h1>\n";
  bool any = false;
  for (auto& a : toc_)
    if (a.level == 2) any = true;
  if (any) {
    o << "<div class=\"toc\"><b>Contents</b><ul>\n";
    for (auto& a : toc_)
      if (a.level == 2) o << "<li><a href=\"#" << esc(a.id) << "\">" << esc(a.text) << "</a></li>\n";
    o << "</ul></div>\n";
  }
  o << body_ << "</body>\n</html>\n";
  return o.str();
}

void HtmlReport::write(const std::string& path) const { io::writeFileAtomic(path, str()); }

ReportSummary buildReport(const std::string& dir_text, const std::string& out_text,
                          const std::string& title) {
  const fs::path dir(dir_text);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir_text + ": no such directory");
  const fs::path out = out_text.empty() ? dir / "report.html" : fs::path(out_text);
  const fs::path out_dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const Scan scan = scanDirectory(dir, out);

  HtmlReport page(title);
  ReportSummary sum;
  sum.path = out.string();
  sum.skipped = scan.skipped;
  page.rawHtml("<p class=\"note\">Generated by <code>biped report</code> from <code>" + esc(dir_text) +
               "</code>. Static page: no scripts, nothing loaded from the network; the figures biped "
               "drew are inline SVG, other SVG files are shown as images.</p>\n");
  for (const auto& sec : scan.sections) SectionBuilder(sec, dir, out_dir, sum).build(page, dir);
  if (sum.sections == 0) throw InputError(dir_text + ": nothing to report (no outputs found)");
  page.write(out.string());
  return sum;
}

}  // namespace biped::report
