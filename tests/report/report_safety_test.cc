// The report is a file people mail: whatever is in the directory, the page runs no script,
// loads nothing, shows every text escaped and does not follow links out of the directory.
// (The same in a real browser: browser_test.cc.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "biped/core/error.h"
#include "biped/report/html_report.h"
#include "biped/report/plots.h"
#include "biped/report/svg_plot.h"
#include "report/svg_safety.h"
#include "report_test_util.h"

namespace biped::report {
namespace {

using test::put;
using test::slurp;
using test::tmpDir;

// The report.html built from a fresh directory holding `files` (name, content).
std::string reportOf(const std::string& name, const std::vector<std::pair<std::string, std::string>>& files) {
  const std::string d = tmpDir(name);
  for (const auto& [file, text] : files) put(d + "/" + file, text);
  return slurp(buildReport(d).path);
}

// What an attacker's SVG tries, each on its own, behind a faked marker so that it reaches
// the whitelist rather than failing on the marker.
TEST(SvgSafety, WhitelistRefusesEveryActiveConstruct) {
  const std::string open = svgRootOpen() + " width=\"10\" height=\"10\"";
  const std::vector<std::pair<std::string, std::string>> hostile = {
      {"script element", open + "><script>document.title='x'</script></svg>"},
      {"upper-case script", open + "><SCRIPT>document.title='x'</SCRIPT></svg>"},
      {"onload", open + " onload=\"document.title='x'\"></svg>"},
      {"ONLOAD", open + " ONLOAD=\"document.title='x'\"></svg>"},
      {"onclick on a child", open + "><rect onclick=\"x()\" width=\"1\" height=\"1\"/></svg>"},
      {"foreignObject", open + "><foreignObject><img src=\"x\" onerror=\"y()\"/></foreignObject></svg>"},
      {"xlink:href", open + "><a xlink:href=\"javascript:x()\"><rect width=\"1\" height=\"1\"/></a></svg>"},
      {"href on a whitelisted element", open + "><rect href=\"javascript:x()\" width=\"1\" height=\"1\"/></svg>"},
      {"use", open + "><use href=\"#a\"/></svg>"},
      {"image", open + "><image href=\"http://example.org/x.png\"/></svg>"},
      {"style element", open + "><style>@import url(http://example.org/x.css)</style></svg>"},
      {"style attribute", open + "><rect style=\"fill:red\" width=\"1\" height=\"1\"/></svg>"},
      {"external url()", open + "><rect fill=\"url(http://example.org/#a)\" width=\"1\" height=\"1\"/></svg>"},
      {"javascript in a value", open + "><rect fill=\"javascript:x()\" width=\"1\" height=\"1\"/></svg>"},
      {"set", open + "><set attributeName=\"href\" to=\"javascript:x()\"/></svg>"},
      {"animate href", open + "><rect width=\"1\" height=\"1\"><animate attributeName=\"href\" values=\"a\"/></rect></svg>"},
      {"comment", open + "><!-- <script>x()</script> --></svg>"},
      {"CDATA", open + "><text><![CDATA[<script>x()</script>]]></text></svg>"},
      {"doctype entity", "<!DOCTYPE svg [<!ENTITY x \"y\">]>" + open + "></svg>"},
      {"unknown entity", open + "><text>&x;</text></svg>"},
      {"single quotes", open + "><rect width='1' height=\"1\"/></svg>"},
      {"unquoted", open + "><rect width=1 height=\"1\"/></svg>"},
      {"content after the root", open + "></svg><script>x()</script>"},
      {"text outside <text>", open + ">hello</svg>"},
      {"unbalanced", open + "><g></svg>"},
      {"title (an HTML integration point)", open + "><title>t</title></svg>"},
      {"foreign namespace", "<svg xmlns=\"http://www.w3.org/1999/xhtml\" data-biped=\"plot\"></svg>"},
      {"no marker", "<svg xmlns=\"http://www.w3.org/2000/svg\"><rect width=\"1\" height=\"1\"/></svg>"},
  };
  for (const auto& [what, svg] : hostile) EXPECT_NE(whyNotInline(svg), "") << what << ": " << svg;
  EXPECT_EQ(whyNotInline(open + "><rect width=\"1\" height=\"1\" fill=\"url(#a)\"/><text x=\"1\">a &lt; b &amp; "
                                "&#955;</text></svg>\n"),
            "");
}

// Every picture the project draws passes the whitelist, so it stays inline SVG.
TEST(SvgSafety, TheProjectsOwnPicturesPass) {
  const auto d = test::dampedTrajectory();
  EXPECT_EQ(whyNotInline(phasePortrait(d, 1, "x").str()), "");
  EXPECT_EQ(whyNotInline(timeSeriesSvg(d, "x & <y>")), "");
  EXPECT_EQ(whyNotInline(bipedFigureSvg(d, BipedGeometry{}, "x")), "");
  EXPECT_EQ(whyNotInline(fitSvg("fit", d.t, d.theta1, d.theta2, "theta1 [rad]")), "");
  EXPECT_EQ(whyNotInline(barChartSvg("bars", {"a", "b"}, {{"lqr", {0.5, NAN}, ""}}, "score", 1.0)), "");
  EXPECT_EQ(whyNotInline("<?xml version=\"1.0\"?>\n" + phasePortrait(d, 2, "x").str()), "");
}

// Whether a tag (the text between '<' and '>') is active: a script, an embedded document,
// a comment, an event handler, a style, a link or a reference out of the document.
bool activeTag(const std::string& tag) {
  for (const char* bad : {"script", "foreignObject", "!", "title", "a ", "style", "use", "image", "set"})
    if (tag.rfind(bad, 0) == 0 || tag.rfind(std::string("/") + bad, 0) == 0) return true;
  for (size_t i = tag.find('='); i != std::string::npos; i = tag.find('=', i + 1)) {
    size_t b = i;
    while (b > 0 && tag[b - 1] != ' ') --b;
    const std::string name = tag.substr(b, i - b);
    if (name.rfind("on", 0) == 0 || name.find("href") != std::string::npos || name == "style") return true;
    const size_t e = tag.find('"', i + 2);
    const std::string value = tag.substr(i + 1, e == std::string::npos ? std::string::npos : e - i - 1);
    if (value.find("javascript") != std::string::npos || value.find("url(h") != std::string::npos) return true;
  }
  return false;
}

// Random edits of a real plot: whatever the whitelist lets through holds no active tag
// (text content may say anything: it is text, and it cannot hold '<', '>' or a bare '&').
TEST(SvgSafety, NothingActiveSlipsThroughRandomEdits) {
  const std::string base = phasePortrait(test::dampedTrajectory(), 1, "x").str();
  const std::vector<std::string> inserts = {"<script>", "</svg><script>", " onload=\"x()\"", "<a href=\"j\">",
                                            "javascript:", "<!--", "\"", "'", "<", ">", "&", " style=\"a\"",
                                            "<foreignObject>", "<title>", " xlink:href=\"#a\"", "url(http:",
                                            "<set attributeName=\"x\"/>", "&amp;", " x=\"url(#c)\""};
  uint64_t state = 12345;
  auto next = [&] {  // SplitMix64
    uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  int accepted = 0;
  for (int k = 0; k < 5000; ++k) {
    std::string s = base;
    for (int edits = 1 + next() % 3; edits > 0; --edits) s.insert(next() % s.size(), inserts[next() % inserts.size()]);
    if (!whyNotInline(s).empty()) continue;
    ++accepted;
    for (size_t i = s.find('<'); i != std::string::npos; i = s.find('<', i + 1)) {
      const std::string tag = s.substr(i + 1, s.find('>', i) - i - 1);
      EXPECT_FALSE(activeTag(tag)) << "accepted <" << tag << ">";
    }
  }
  EXPECT_GT(accepted, 10);  // harmless edits (text into a <text>, &amp;) do pass
  EXPECT_LT(accepted, 5000);
}

TEST(SvgSafety, ForeignSvgBecomesADataImage) {
  const std::string evil = "<svg xmlns=\"http://www.w3.org/2000/svg\" onload=\"alert(1)\"><script>alert(2)</script></svg>";
  HtmlReport page("t");
  page.svg(evil, "evil.svg");
  const std::string body = page.body();
  EXPECT_EQ(body.find("<svg"), std::string::npos);
  EXPECT_EQ(body.find("onload"), std::string::npos);
  EXPECT_EQ(body.find("<script"), std::string::npos);
  EXPECT_NE(body.find("<img alt=\"evil.svg\" src=\"data:image/svg+xml;base64," + base64(evil) + "\">"),
            std::string::npos);
  EXPECT_NE(body.find("shown as an image: no biped marker"), std::string::npos);
  EXPECT_EQ(base64("biped"), "YmlwZWQ=");
  EXPECT_EQ(base64("bi"), "Ymk=");
  EXPECT_EQ(base64("bip"), "Ymlw");
  // The project's own plot stays inline markup.
  HtmlReport own("t");
  own.svg(phasePortrait(test::dampedTrajectory(), 1, "x").str(), "phase");
  EXPECT_EQ(own.body().find("<img"), std::string::npos);
  EXPECT_NE(own.body().find(svgRootOpen()), std::string::npos);
}

TEST(HtmlReport, HeadCarriesTheContentSecurityPolicyFirst) {
  const std::string html = HtmlReport("t").str();
  const size_t csp = html.find("<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
                               "style-src 'unsafe-inline'; img-src data:; base-uri 'none'; form-action 'none'\">");
  ASSERT_NE(csp, std::string::npos) << html;
  EXPECT_LT(csp, html.find("<title>"));  // before anything it governs
  EXPECT_LT(csp, html.find("<style>"));
}

// One test per kind of text the report reads: each comes out as text, never as markup.
TEST(HtmlReport, JsonKeysAndValuesAreEscaped) {
  const std::string html = reportOf("json", {{"m.json", "{\"<script>k()</script>\": \"<img src=x onerror=v()>\", \"n\": {\"<b>\": null}}\n"},
                                                {"broken.json", "{\"<script>\": "}});
  EXPECT_NE(html.find("&lt;script&gt;k()&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(html.find("&lt;img src=x onerror=v()&gt;"), std::string::npos);
  EXPECT_NE(html.find("n.&lt;b&gt;</td><td>n/a</td>"), std::string::npos);  // null reads n/a
  EXPECT_NE(html.find("could not read broken.json"), std::string::npos);      // a note, not a failed report
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("<img src=x"), std::string::npos);
}

TEST(HtmlReport, MarkdownStaysText) {
  const std::string html = reportOf("md", {{"notes.md", "# <script>h()</script>\n[x](javascript:alert(1)) <img src=x onerror=\"a()\">\n\n"
                                                "| a | <b onmouseover=x()> |\n|---|---|\n| `<i>` | 1 |\n- <svg onload=y()>\n"}});
  EXPECT_NE(html.find("<h4>&lt;script&gt;h()&lt;/script&gt;</h4>"), std::string::npos);
  EXPECT_NE(html.find("[x](javascript:alert(1)) &lt;img src=x onerror=&quot;a()&quot;&gt;"), std::string::npos);
  EXPECT_NE(html.find("<th>&lt;b onmouseover=x()&gt;</th>"), std::string::npos);
  EXPECT_NE(html.find("<code>&lt;i&gt;</code>"), std::string::npos);
  EXPECT_NE(html.find("<li>&lt;svg onload=y()&gt;</li>"), std::string::npos);
  for (const char* bad : {"<script", "<img src=x", "<b on", "<svg onload", "href=\"javascript"})
    EXPECT_EQ(html.find(bad), std::string::npos) << bad;
}

TEST(HtmlReport, YamlIsShownAsEscapedText) {
  const std::string html = reportOf("yaml", {{"config.yaml", "alpha: 0.2\nnote: \"</pre></details><script>y()</script>\"\n"}});
  EXPECT_NE(html.find("<details><summary>config.yaml</summary><pre>alpha: 0.2\nnote: "
                      "&quot;&lt;/pre&gt;&lt;/details&gt;&lt;script&gt;y()&lt;/script&gt;&quot;\n</pre></details>"),
            std::string::npos);
  EXPECT_EQ(html.find("<script"), std::string::npos);
}

TEST(HtmlReport, CsvCellsAndNamesAreEscaped) {
  const std::string html = reportOf("csv", {{"log.csv", "time,theta1,theta2,omega1,omega2\n0,0,0,0,0\n0.02,<img src=x onerror=c()>,0,0,0\n"},
                                                {"progress.csv", "episode,<script>p()</script>,return,balance_time\n1,2,3,4\n"},
                                                {"<b onclick=f()>'q\".csv", "a\n1\n"}});
  EXPECT_NE(html.find("could not plot log.csv"), std::string::npos);
  EXPECT_NE(html.find("got '&lt;img src=x onerror=c()&gt;'"), std::string::npos);
  EXPECT_NE(html.find("&lt;b onclick=f()&gt;'q&quot;.csv"), std::string::npos);
  // The name percent-encoded in the link: no quote can close the attribute.
  EXPECT_NE(html.find("href=\"%3Cb%20onclick%3Df%28%29%3E%27q%22.csv\""), std::string::npos);
  for (const char* bad : {"<script", "<img src=x", "<b onclick"}) EXPECT_EQ(html.find(bad), std::string::npos) << bad;
}

// A file name cannot turn its link into a javascript: URL, and pages that could run
// scripts of their own are named, not linked.
TEST(HtmlReport, LinksAreRelativeAndInert) {
  const std::string html = reportOf("links", {{"javascript:alert(1)", "x"},
                                                {"page.html", "<script>x()</script>"},
                                                {"data.txt", "x"}});
  EXPECT_NE(html.find("href=\"javascript%3Aalert%281%29\""), std::string::npos);
  EXPECT_EQ(html.find("href=\"javascript:"), std::string::npos);
  EXPECT_EQ(html.find("href=\"page.html\""), std::string::npos);
  EXPECT_NE(html.find("page.html <span class=\"note\">(not linked)</span>"), std::string::npos);
  EXPECT_NE(html.find("href=\"data.txt\""), std::string::npos);
}

TEST(HtmlReport, DoesNotFollowSymbolicLinksOutOfTheDirectory) {
  const std::string outside = tmpDir("outside");
  put(outside + "/secret.md", "SECRET-FILE-CONTENT\n");
  put(outside + "/secret.json", "{\"secret\": \"SECRET-DIR-CONTENT\"}\n");
  const std::string d = tmpDir("links-out");
  put(d + "/notes.md", "kept\n");
  put(d + "/inner.md", "INNER-CONTENT\n");
  ASSERT_EQ(::symlink((outside + "/secret.md").c_str(), (d + "/leak.md").c_str()), 0);
  ASSERT_EQ(::symlink(outside.c_str(), (d + "/leakdir").c_str()), 0);
  ASSERT_EQ(::symlink("inner.md", (d + "/alias.md").c_str()), 0);      // inside: shown
  ASSERT_EQ(::symlink("/nonexistent/x", (d + "/dangling.md").c_str()), 0);
  const ReportSummary s = buildReport(d);
  const std::string html = slurp(s.path);
  EXPECT_EQ(html.find("SECRET"), std::string::npos);
  EXPECT_NE(html.find("kept"), std::string::npos);
  EXPECT_EQ(test::count(html, "INNER-CONTENT"), 2u);  // inner.md and its link alias.md
  ASSERT_EQ(s.skipped.size(), 3u);
  EXPECT_EQ(s.skipped[0].path, d + "/dangling.md");
  EXPECT_EQ(s.skipped[0].reason, "dangling");
  EXPECT_EQ(s.skipped[1].path, d + "/leak.md");
  EXPECT_EQ(s.skipped[1].target, outside + "/secret.md");
  EXPECT_EQ(s.skipped[1].reason, "points outside the directory");
  EXPECT_EQ(s.skipped[2].path, d + "/leakdir");
  EXPECT_NE(html.find("Not included: dangling.md (symbolic link: dangling); leak.md (symbolic link: points "
                      "outside the directory); leakdir (symbolic link: points outside the directory)"),
            std::string::npos);
  EXPECT_EQ(html.find(outside), std::string::npos);  // the page does not say where links point
}

}  // namespace
}  // namespace biped::report
