#include "biped/report/html_report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "biped/io/atomic_file.h"
#include "biped/io/csv.h"
#include "biped/io/error.h"
#include "biped/io/json.h"
#include "biped/report/plots.h"
#include "biped/report/svg_plot.h"

namespace biped::report {

namespace fs = std::filesystem;

namespace {

const char* kStyle = R"(body{font-family:sans-serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#222}
h1{border-bottom:2px solid #444;padding-bottom:.2em}h2{border-bottom:1px solid #bbb;margin-top:2em}
table{border-collapse:collapse;margin:.6em 0}td,th{border:1px solid #ccc;padding:3px 8px;text-align:left;font-size:13px}
th{background:#f0f0f0}td.n{text-align:right;font-family:monospace}figure{margin:1em 0;display:inline-block;vertical-align:top}
figcaption{font-size:12px;color:#555}pre{background:#f7f7f7;padding:.6em;overflow-x:auto;font-size:12px}
figure.half svg{width:520px}.toc{font-size:14px}.note{color:#666;font-size:13px}svg{max-width:100%;height:auto})";

std::string esc(const std::string& s) { return escapeXml(s); }

bool looksNumeric(const std::string& s) {
  if (s.empty()) return false;
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

std::string fmt(double v) {
  if (!std::isfinite(v)) return "n/a";
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

std::string jsonText(const io::Json& j) {
  switch (j.type()) {
    case io::Json::Type::kNull: return "null";
    case io::Json::Type::kBool: return j.boolean() ? "true" : "false";
    case io::Json::Type::kNumber: return fmt(j.number());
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

// Rows of a simple CSV file (no quoting), '#' lines skipped.
std::vector<std::vector<std::string>> readSimpleCsv(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(io::readFile(path));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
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
// consecutive lines.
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

std::string stripXmlHeader(std::string s) {
  if (s.rfind("<?xml", 0) == 0) {
    const size_t e = s.find("?>");
    if (e != std::string::npos) s.erase(0, e + 2);
  }
  return s;
}

int svgOrder(const std::string& name) {
  static const std::vector<std::string> first = {"phase_theta1.svg", "phase_theta2.svg",
                                                 "time_series.svg", "learning_curve.svg"};
  auto it = std::find(first.begin(), first.end(), name);
  return it == first.end() ? 100 : static_cast<int>(it - first.begin());
}

// A CSV in the SPEC log columns (a trajectory or a recorded log): its header has
// time, theta1, theta2, omega1, omega2.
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

struct Section {
  fs::path dir;
  int priority = 9;
  std::string kind;
};

// What kind of output a directory holds, which sets the section order: identification,
// training, scenarios, robustness, then the rest.
Section classify(const fs::path& dir) {
  Section s{dir, 9, "outputs"};
  auto has = [&](const char* f) { return fs::exists(dir / f); };
  if (has("identify.json")) s = {dir, 1, "identification"};
  else if (has("progress.csv") || has("policy.qtable")) s = {dir, 2, "training"};
  else if (has("metrics.json")) s = {dir, 3, "scenario"};
  else if (has("robustness.csv")) s = {dir, 4, "robustness"};
  else if (has("results.csv")) s = {dir, 5, "paper reproduction"};
  else {
    std::error_code ec;
    for (auto& e : fs::directory_iterator(dir, ec))
      if (e.is_regular_file() && isTrajectoryCsv(e.path())) {
        s = {dir, 0, "recorded log / trajectory"};
        break;
      }
  }
  return s;
}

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
  body_ += std::string(half ? "<figure class=\"half\">\n" : "<figure>\n") + stripXmlHeader(svg_text);
  if (!caption.empty()) body_ += "<figcaption>" + esc(caption) + "</figcaption>\n";
  body_ += "</figure>\n";
  return *this;
}

HtmlReport& HtmlReport::preformatted(const std::string& text) {
  body_ += "<pre>" + esc(text) + "</pre>\n";
  return *this;
}

std::string HtmlReport::str() const {
  std::ostringstream o;
  o << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" << esc(title_)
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

  std::vector<fs::path> dirs{dir};
  for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (ec) break;
    if (it->is_directory() && it->path().filename().string()[0] != '.') dirs.push_back(it->path());
  }
  std::vector<Section> sections;
  for (auto& d : dirs) sections.push_back(classify(d));
  std::stable_sort(sections.begin() + 1, sections.end(), [](const Section& a, const Section& b) {
    return a.priority != b.priority ? a.priority < b.priority : a.dir < b.dir;
  });

  HtmlReport page(title);
  ReportSummary sum;
  sum.path = out.string();
  page.rawHtml("<p class=\"note\">Generated by <code>biped report</code> from <code>" + esc(dir_text) +
               "</code>. Static page: every figure is inline SVG, nothing is loaded from the network.</p>\n");
  for (const auto& sec : sections) {
    std::vector<fs::path> files;
    for (auto& e : fs::directory_iterator(sec.dir, ec))
      if (e.is_regular_file() && e.path().filename().string()[0] != '.' &&
          fs::weakly_canonical(e.path()) != fs::weakly_canonical(out))
        files.push_back(e.path());
    std::sort(files.begin(), files.end());
    if (files.empty()) continue;
    const std::string rel = sec.dir == dir ? std::string(".") : fs::relative(sec.dir, dir).string();
    HtmlReport part("");  // collects this section's body, appended only if non-empty
    bool content = false;
    auto name = [](const fs::path& p) { return p.filename().string(); };
    auto link = [&](const fs::path& p) {
      return "<a href=\"" + esc(fs::relative(p, out_dir).string()) + "\">" + esc(name(p)) + "</a>";
    };

    // Numbers first.
    for (auto& f : files) {
      const std::string n = name(f);
      if (f.extension() != ".json") continue;
      const std::string text = io::readFile(f.string());
      if (n == "identify.json") {
        const io::Json j = io::Json::parse(text, f.string());
        if (j.has("parameters") && j["parameters"].isObject()) {
          std::vector<std::vector<std::string>> rows;
          for (auto& kv : j["parameters"].items()) {
            // Not a structured binding: clang 14 (the fuzz build) cannot capture one.
            const std::string& k = kv.first;
            const io::Json& v = kv.second;
            auto get = [&](const char* key) { return v.isObject() && v.has(key) ? jsonText(v[key]) : ""; };
            rows.push_back({k, get("value"), get("std_error"), get("ci95")});
          }
          part.rawHtml("<h4>Identified parameters (" + link(f) + ")</h4>\n");
          part.table({"parameter", "value", "std. error", "95 % interval"}, rows);
          ++sum.tables;
        }
        std::vector<std::pair<std::string, std::string>> rest;
        for (auto& [k, v] : j.items())
          if (k != "parameters") rest.emplace_back(k, jsonText(v));
        if (!rest.empty()) part.keyValues(rest);
      } else {
        std::vector<std::pair<std::string, std::string>> rows;
        for (auto& kv : flattenJson(text, f.string()))
          if (kv.first.rfind("per_run", 0) != 0) rows.push_back(kv);
        part.rawHtml("<h4>" + link(f) + "</h4>\n");
        part.keyValues(rows);
        ++sum.tables;
      }
      content = true;
    }
    for (auto& f : files) {
      const std::string n = name(f);
      if (n == "robustness.csv" || n == "results.csv") {
        const auto rows = readSimpleCsv(f.string());
        if (rows.empty()) continue;
        part.rawHtml("<h4>" + link(f) + "</h4>\n");
        part.table(rows.front(), std::vector<std::vector<std::string>>(rows.begin() + 1, rows.end()));
        ++sum.tables;
        content = true;
      } else if (f.extension() == ".md") {
        part.rawHtml("<h4>" + link(f) + "</h4>\n" + markdownHtml(io::readFile(f.string())));
        content = true;
      }
    }
    // Pictures: the directory's SVGs, phase portraits first; curves drawn from data
    // files where no picture of them exists.
    std::vector<fs::path> svgs;
    for (auto& f : files)
      if (f.extension() == ".svg") svgs.push_back(f);
    std::stable_sort(svgs.begin(), svgs.end(), [](const fs::path& a, const fs::path& b) {
      return svgOrder(a.filename().string()) < svgOrder(b.filename().string());
    });
    const bool has_phase = fs::exists(sec.dir / "phase_theta1.svg");
    for (auto& f : files) {
      const std::string n = name(f);
      try {
        if (n == "progress.csv" && !fs::exists(sec.dir / "learning_curve.svg")) {
          part.svg(learningCurveSvg(io::CsvTable::read(f.string()), rel), "learning curves from " + n);
          ++sum.figures;
          content = true;
        } else if (!has_phase && isTrajectoryCsv(f)) {
          const auto d = TrajectoryData::fromCsv(io::CsvTable::read(f.string()));
          const std::string what = rel + "/" + n;
          part.svg(phasePortrait(d, 1, what).str(), "from " + n, true);
          part.svg(phasePortrait(d, 2, what).str(), "from " + n, true);
          part.svg(timeSeriesSvg(d, what), "from " + n);
          sum.figures += 3;
          content = true;
        }
      } catch (const InputError& e) {
        part.rawHtml("<p class=\"note\">" + esc(std::string("could not plot: ") + e.what()) + "</p>\n");
      }
    }
    for (auto& f : svgs) {
      part.svg(io::readFile(f.string()), name(f), name(f).rfind("phase_", 0) == 0);
      ++sum.figures;
      content = true;
    }
    // Everything else, linked.
    std::vector<std::string> others;
    for (auto& f : files) {
      const std::string ext = f.extension().string();
      if (ext == ".svg" || ext == ".json" || ext == ".md" || name(f) == "robustness.csv" ||
          name(f) == "results.csv" || name(f) == "report.html")
        continue;
      const auto bytes = fs::file_size(f, ec);
      others.push_back(link(f) + " <span class=\"note\">(" + std::to_string(ec ? 0 : bytes) + " bytes)</span>");
    }
    if (!others.empty()) {
      std::string list = "<p class=\"note\">Files: ";
      for (size_t i = 0; i < others.size(); ++i) list += (i ? ", " : "") + others[i];
      part.rawHtml(list + "</p>\n");
      // Small YAML files (models, configs) shown folded.
      for (auto& f : files)
        if (f.extension() == ".yaml" && fs::file_size(f, ec) < 6000)
          part.rawHtml("<details><summary>" + esc(name(f)) + "</summary><pre>" +
                       esc(io::readFile(f.string())) + "</pre></details>\n");
    }
    if (!content && others.empty()) continue;
    page.heading(sec.dir == dir && fs::exists(dir / "README.md") ? std::string("overview")
                                                                  : sec.kind + ": " + rel,
                 2);
    page.rawHtml(part.body());
    ++sum.sections;
  }
  if (sum.sections == 0) throw InputError(dir_text + ": nothing to report (no outputs found)");
  page.write(out.string());
  return sum;
}

}  // namespace biped::report
