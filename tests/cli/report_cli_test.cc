// biped report as a user runs it: the page is written, every symbolic link it did not
// follow is named on stderr with its target, and a missing directory is a one-line error.
#include <gtest/gtest.h>
#include <unistd.h>

#include "cli_test_util.h"

namespace biped::testing {
namespace {

TEST(ReportCli, NamesEverySkippedLinkAndWritesThePage) {
  const std::string outside = tempDir("report-cli-outside");
  writeText(outside + "/secret.md", "SECRET\n");
  const std::string d = tempDir("report-cli");
  writeText(d + "/notes.md", "# notes\n");
  ASSERT_EQ(::symlink((outside + "/secret.md").c_str(), (d + "/leak.md").c_str()), 0);
  const RunResult r = runBiped("report --dir " + d + " --title T");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("report: skipped symbolic link " + d + "/leak.md -> " + outside +
                       "/secret.md (points outside the directory)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("wrote " + d + "/report.html: 1 sections"), std::string::npos) << r.out;
  const std::string html = slurp(d + "/report.html");
  EXPECT_EQ(html.find("SECRET"), std::string::npos);
  EXPECT_NE(html.find("<title>T</title>"), std::string::npos);

  const RunResult missing = runBiped("report --dir " + d + "/nope");
  EXPECT_NE(missing.code, 0);
  EXPECT_NE(missing.out.find(d + "/nope: no such directory"), std::string::npos) << missing.out;
}

}  // namespace
}  // namespace biped::testing
