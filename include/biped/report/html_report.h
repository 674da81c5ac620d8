#pragma once
// A static, self-contained HTML page that gathers a run's pictures and numbers, safe to
// mail whatever the directory held: a Content-Security-Policy forbids scripts and network
// loads, the project's own plots are inline SVG and every other SVG an <img> (data: URI),
// all text is escaped, and symbolic links out of the directory are not followed.
// HtmlReport is the page builder; buildReport turns an output directory into one.
#include <string>
#include <utility>
#include <vector>

namespace biped::report {

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);
  HtmlReport& heading(const std::string& text, int level = 2, const std::string& anchor = "");
  HtmlReport& paragraph(const std::string& text);  // escaped
  HtmlReport& rawHtml(const std::string& html);    // trusted markup from this project only
  HtmlReport& keyValues(const std::vector<std::pair<std::string, std::string>>& rows);
  HtmlReport& table(const std::vector<std::string>& header,
                    const std::vector<std::vector<std::string>>& rows);
  // Inline when the project drew it (its marker, and the whitelist of report/svg_safety.h
  // passes), else as an <img> from a data: URI, the caption saying why. `half`: drawn at
  // half the page width, so two sit side by side (phase portraits).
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

// A symbolic link under the directory that the report did not follow.
struct SkippedLink {
  std::string path;    // the link, as under the directory the user named
  std::string target;  // where it points (resolved; empty when dangling)
  std::string reason;  // "points outside the directory", "dangling", ...
};

struct ReportSummary {
  std::string path;      // the written report.html
  int sections = 0;      // directories with something to show
  int figures = 0;       // SVG figures (inline, or as images when not drawn by biped)
  int tables = 0;
  std::vector<SkippedLink> skipped;  // links not followed, in path order
};

// Scans `dir` (recursively, sorted) for the project's outputs — identify.json,
// progress.csv / summary.json (training), metrics.json + trajectory.csv + *.svg
// (scenarios, simulate), robustness.md, other *.json / *.md / *.yaml — and writes `out`
// (default DIR/report.html): one section per directory, a picture of the biped for every
// trajectory. Symbolic links to directories, dangling ones and ones pointing outside `dir`
// are not followed (listed in the summary and named in the page). A file that cannot be
// read becomes a note in the page. Throws InputError if `dir` does not exist or holds
// nothing to report.
ReportSummary buildReport(const std::string& dir, const std::string& out = "",
                          const std::string& title = "biped report");

// Flattens a JSON document's scalars to "a.b" → text rows (arrays of numbers shown
// inline, arrays of objects summarized by their length).
std::vector<std::pair<std::string, std::string>> flattenJson(const std::string& json_text,
                                                             const std::string& source);

}  // namespace biped::report
