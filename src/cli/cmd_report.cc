// biped report: gathers an output directory's pictures and numbers into one static
// report.html (inline SVG, no scripts, no network).
#include <cstdio>

#include "cli/command.h"
#include "biped/report/html_report.h"

namespace biped::cli {
namespace {

struct Args {
  std::string dir;
  std::string out;
  std::string title = "biped report";
};

void setup(CLI::App& root) {
  auto args = std::make_shared<Args>();
  auto* cmd = root.add_subcommand(
      "report", "Write a static report.html gathering the pictures and numbers under a directory");
  cmd->add_option("--dir", args->dir,
                  "Directory of outputs (identify, train, scenario, robustness, simulate ...), searched recursively")
      ->required();
  cmd->add_option("--out", args->out, "HTML file to write (default: DIR/report.html)");
  cmd->add_option("--title", args->title, "Page title")->capture_default_str();
  cmd->callback([args] {
    const auto s = report::buildReport(args->dir, args->out, args->title);
    std::printf("wrote %s: %d sections, %d figures, %d tables\n", s.path.c_str(), s.sections,
                s.figures, s.tables);
  });
}

}  // namespace

BIPED_COMMAND("report", setup);

}  // namespace biped::cli
