// biped report: gathers an output directory's pictures and numbers into one static
// report.html that runs no script and loads nothing, whatever the directory holds.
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
                  "Directory of outputs (identify, train, scenario, robustness, simulate ...), searched "
                  "recursively; symbolic links out of it are not followed (each one skipped is named on stderr)")
      ->required();
  cmd->add_option("--out", args->out, "HTML file to write (default: DIR/report.html)");
  cmd->add_option("--title", args->title, "Page title")->capture_default_str();
  cmd->callback([args] {
    const auto s = report::buildReport(args->dir, args->out, args->title);
    for (const auto& l : s.skipped)
      std::fprintf(stderr, "report: skipped symbolic link %s%s%s (%s)\n", l.path.c_str(),
                   l.target.empty() ? "" : " -> ", l.target.c_str(), l.reason.c_str());
    std::printf("wrote %s: %d sections, %d figures, %d tables\n", s.path.c_str(), s.sections,
                s.figures, s.tables);
  });
}

}  // namespace

BIPED_COMMAND("report", setup);

}  // namespace biped::cli
