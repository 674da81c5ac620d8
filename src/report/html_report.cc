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
#include "biped/core/error.h"
#include "biped/io/json.h"
#include "biped/model/model_yaml.h"
#include "biped/report/plots.h"
#include "biped/report/svg_plot.h"
#include "report/format.h"
#include "report/html_text.h"
#include "report/report_scan.h"
#include "report/svg_safety.h"

namespace biped::report {

namespace fs = std::filesystem;

namespace {

using namespace html;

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

int svgOrder(const std::string& name) {
  static const std::vector<std::string> first = {"phase_theta1.svg", "phase_theta2.svg",
                                                 "time_series.svg", "learning_curve.svg"};
  auto it = std::find(first.begin(), first.end(), name);
  return it == first.end() ? 100 : static_cast<int>(it - first.begin());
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
