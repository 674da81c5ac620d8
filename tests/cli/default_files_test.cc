// The program's default files are found from any working directory (cli dataFile).
#include <gtest/gtest.h>

#include "cli_test_util.h"

namespace biped {
namespace {

// Runs the program with `dir` as the working directory (runBiped uses the source tree),
// after the environment assignments `env` ("" or "NAME=VALUE ").
testing::RunResult runIn(const std::string& dir, const std::string& args, const std::string& env = "") {
  const std::string cmd = "cd " + dir + " && " + env + BIPED_EXE + " " + args + " 2>&1";
  testing::RunResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(DefaultFiles, RobustnessFindsItsBaseScenarioOutsideTheSourceTree) {
  const std::string d = testing::tempDir("default-files");
  const std::string model = std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml";
  const auto r = runIn(d, "robustness --model " + model +
                              " --controller lqr --plant analytic --quick --set scenario.duration=0.5 --out " +
                              d + "/rob");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(std::string(BIPED_SOURCE_DIR) + "/models/scenarios/dsp_to_ssp.yaml"), std::string::npos)
      << r.out;
  EXPECT_TRUE(testing::exists(d + "/rob/robustness.json"));
}

TEST(DefaultFiles, BipedDataDirIsSearchedBeforeTheSourceTree) {
  // A copy of the base scenario under BIPED_DATA_DIR with a name no other root has.
  const std::string d = testing::tempDir("default-files-env");
  std::system(("mkdir -p " + d + "/data/models/scenarios && cp " + std::string(BIPED_SOURCE_DIR) +
               "/models/scenarios/dsp_to_ssp.yaml " + d + "/data/models/scenarios/").c_str());
  const std::string model = std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml";
  const auto r = runIn(d, "robustness --model " + model +
                              " --controller lqr --plant analytic --quick --set scenario.duration=0.5 --out " +
                              d + "/rob",
                       "BIPED_DATA_DIR=" + d + "/data ");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(d + "/data/models/scenarios/dsp_to_ssp.yaml"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace biped
