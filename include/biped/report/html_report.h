#pragma once
// A static, self-contained HTML page (no scripts, no network: SVGs are inlined) that
// gathers a run's pictures and numbers. HtmlReport is the page builder; buildReport
// turns an output directory of the project's files into one.
#include <string>
#include <utility>
#include <vector>

namespace biped::report {

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);
  HtmlReport& heading(const std::string& text, int level = 2, const std::string& anchor = "");
  HtmlReport& paragraph(const std::string& text);  // escaped
  HtmlReport& rawHtml(const std::string& html);    // trusted markup from this project
  HtmlReport& keyValues(const std::vector<std::pair<std::string, std::string>>& rows);
  HtmlReport& table(const std::vector<std::string>& header,
                    const std::vector<std::vector<std::string>>& rows);
  // `half`: drawn at half the page width, so two sit side by side (phase portraits).
  HtmlReport& svg(const std::string& svg_text, const std::string& caption = "", bool half = false);
  HtmlReport& preformatted(const std::string& text);
  std::string str() const;
  const std::string& body() const { return body_; }  // the content without the page frame
  void write(const std::string& path) const;  // atomic

 private:
  struct Anchor { std::string id, text; int level; };
  std::string title_;
  std::string body_;
  std::vector<Anchor> toc_;
};

struct ReportSummary {
  std::string path;      // the written report.html
  int sections = 0;      // directories with something to show
  int figures = 0;       // inline SVGs
  int tables = 0;
};

// Scans `dir` (recursively, sorted) for the project's outputs — identify.json,
// progress.csv / summary.json (training), metrics.json + trajectory.csv + *.svg
// (scenarios, simulate), robustness.csv, other *.json / *.md — and writes `out`
// (default DIR/report.html): one section per directory, figures inlined.
// Throws InputError if `dir` does not exist or holds nothing to report.
ReportSummary buildReport(const std::string& dir, const std::string& out = "",
                          const std::string& title = "biped report");

// Flattens a JSON document's scalars to "a.b" → text rows (arrays of numbers shown
// inline, arrays of objects summarized by their length).
std::vector<std::pair<std::string, std::string>> flattenJson(const std::string& json_text,
                                                             const std::string& source);

}  // namespace biped::report
