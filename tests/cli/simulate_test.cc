#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>

#include "cli_test_util.h"
#include "biped/io/csv.h"

namespace biped {
namespace {

using testing::runBiped;

TEST(SimulateCli, WritesTheTrajectoryColumnsOneRowPerControlStep) {
  const std::string dir = testing::tempDir("sim");
  auto r = runBiped("simulate --model models/paper_biped.yaml --controller lqr --duration 1 --out " +
                    dir + "/t.csv");
  ASSERT_EQ(r.code, 0) << r.out;
  auto t = io::CsvTable::read(dir + "/t.csv");
  const std::vector<std::string> cols = {"time",   "theta1", "theta2", "omega1",
                                         "omega2", "tau1",   "tau2",   "trunk_mass"};
  EXPECT_EQ(t.names(), cols);
  EXPECT_EQ(t.rows(), 51u);
  EXPECT_DOUBLE_EQ(t.column("time")[0], 0.0);
  EXPECT_NEAR(t.column("time")[50], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(t.column("trunk_mass")[10], 8.5);
  for (double tau : t.column("tau1")) EXPECT_LE(std::fabs(tau), 10.0);
}

TEST(SimulateCli, TorqueCsvIsReplayedHeld) {
  const std::string dir = testing::tempDir("simtau");
  testing::writeText(dir + "/tau.csv", "time,tau1\n0,1.0\n0.05,-2.0\n");
  auto r = runBiped("simulate --model models/paper_biped.yaml --plant analytic --duration 0.1 "
                    "--initial 0,0,0,0 --torque-csv " + dir + "/tau.csv --out " + dir + "/t.csv");
  ASSERT_EQ(r.code, 0) << r.out;
  auto t = io::CsvTable::read(dir + "/t.csv");
  EXPECT_DOUBLE_EQ(t.column("tau1")[0], 1.0);
  EXPECT_DOUBLE_EQ(t.column("tau1")[2], 1.0);   // t = 0.04
  EXPECT_DOUBLE_EQ(t.column("tau1")[3], -2.0);  // t = 0.06
}

TEST(SimulateCli, BadInputGetsOneLineNamingFileAndKey) {
  const std::string dir = testing::tempDir("simbad");
  auto r = runBiped("simulate --model models/paper_biped.yaml --set ankle.stifness=3 --out " + dir + "/t.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "biped: error: models/paper_biped.yaml: unknown key 'ankle.stifness' (did you mean "
                   "'ankle.stiffness'?)\n");
  EXPECT_FALSE(testing::exists(dir + "/t.csv"));

  testing::writeText(dir + "/tau.csv", "time,tau1\n0,1\n0.1,2\n0.1,3\n");
  r = runBiped("simulate --model models/paper_biped.yaml --torque-csv " + dir + "/tau.csv --out " + dir + "/t.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find(dir + "/tau.csv:4: column 'time': not strictly increasing"), std::string::npos) << r.out;

  r = runBiped("simulate --model models/nope.yaml --out " + dir + "/t.csv");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("models/nope.yaml: cannot open file"), std::string::npos) << r.out;
}

TEST(SimulateCli, DivergenceStopsWithAMessageAndWritesNothing) {
  // A 1e6 N m/rad knee spring with a 20 ms RK4 substep (the twin's fixed-step RK4,
  // --integrator other than vern7) is numerically unstable.
  const std::string dir = testing::tempDir("simdiv");
  auto r = runBiped("simulate --model models/paper_biped.yaml --plant analytic --integrator rkm --substep 0.02 "
                    "--set knee.stiffness=1e6 --duration 10 --out " + dir + "/t.csv");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("non-finite"), std::string::npos) << r.out;
  EXPECT_FALSE(testing::exists(dir + "/t.csv"));
}

}  // namespace
}  // namespace biped
