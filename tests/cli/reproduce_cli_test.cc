// biped reproduce-paper on a tiny budget: the outputs of docs/formats.md exist and read as plain
// CSV, and the paper's configuration never survives more than two control steps
// (one ±10 N m step leaves θ2 next to its bound and still moving away).
#include <gtest/gtest.h>

#include <sstream>
#include <vector>

#include "cli_test_util.h"

namespace biped::testing {
namespace {

TEST(ReproduceCli, WritesItsOutputsAndThePaperRowsFailWithinTwoSteps) {
  const std::string d = tempDir("reproduce");
  const auto r = runBiped("reproduce-paper --out " + d +
                          " --episodes 300 --seeds 2 --working-episodes 20 --eval-episodes 4 --quick"
                          " --set learning.planning.horizon=1");  // one-step sweeps: seconds, not minutes
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"results.csv", "results.md", "README.md", "fig_m4_theta1.svg", "fig_m8.5_theta2.svg",
                        "phase/lqr_m4_theta1.svg", "policies/working_seed1.qtable"})
    EXPECT_TRUE(exists(d + "/" + f)) << f;
  const std::string csv = slurp(d + "/results.csv");
  EXPECT_EQ(csv.rfind("config,alpha,gamma,trunk_mass,seeds,success_rate,mean_balance_time,longest_episode_steps", 0),
            0u);
  // Plain split (empty cells are missing values, which CsvTable refuses).
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 11u);  // header + 3 (alpha, gamma) x 2 masses, working x 2, lqr x 2
  auto col = [&](const std::string& name) {
    for (size_t k = 0; k < rows[0].size(); ++k)
      if (rows[0][k] == name) return k;
    ADD_FAILURE() << "no column " << name;
    return size_t(0);
  };
  const size_t longest = col("longest_episode_steps"), success = col("success_rate");
  for (size_t i = 1; i <= 6; ++i) {
    EXPECT_EQ(rows[i][0], "paper");
    EXPECT_LE(std::stod(rows[i][longest]), 2) << "paper row " << i;
    EXPECT_EQ(std::stod(rows[i][success]), 0.0) << "paper row " << i;
  }
  for (size_t i = 9; i <= 10; ++i) EXPECT_EQ(std::stod(rows[i][success]), 1.0) << "lqr row " << i;
}

}  // namespace
}  // namespace biped::testing
