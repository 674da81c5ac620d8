// A sweep run locally in parallel and the same sweep run cell by cell with --index and
// merged with --collect must give the same results table, byte for byte.
#include <gtest/gtest.h>
#include <unistd.h>

#include "cli_test_util.h"

namespace biped {
namespace {

using testing::runBiped;

const char* kSweep = R"(
model: models/paper_biped.yaml
configs:
  - {name: g0.8, set: {episodes: 60, learning.gamma: 0.8, learning.planning.every: 0, learning.alpha.start: 0.2}}
  - {name: g0.95, set: {episodes: 60, learning.gamma: 0.95, learning.planning.every: 0, learning.alpha.start: 0.2}}
seeds: [3, 4]
evaluate: {episodes: 4, seed: 9, plant: analytic, duration: 0.5, trunk_masses: [4, 8.5]}
threads: 2
)";

TEST(SweepCli, LocalAndIndexPlusCollectGiveTheSameTable) {
  const std::string dir = testing::tempDir("sweep");
  testing::writeText(dir + "/s.yaml", kSweep);
  auto r = runBiped("sweep " + dir + "/s.yaml --count");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out, "4\n");
  r = runBiped("sweep " + dir + "/s.yaml --out " + dir + "/local");
  ASSERT_EQ(r.code, 0) << r.out;
  for (int i = 3; i >= 0; --i) {  // any order, as a job array would
    r = runBiped("sweep " + dir + "/s.yaml --out " + dir + "/array --index " + std::to_string(i));
    ASSERT_EQ(r.code, 0) << r.out;
  }
  r = runBiped("sweep --collect " + dir + "/array");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string local = testing::slurp(dir + "/local/results.csv");
  EXPECT_EQ(local, testing::slurp(dir + "/array/results.csv"));
  EXPECT_EQ(testing::slurp(dir + "/local/results.md"), testing::slurp(dir + "/array/results.md"));
  // One row per config and evaluation mass, after the comment and the header.
  EXPECT_NE(local.find("\ng0.8,4,2,"), std::string::npos) << local;
  EXPECT_NE(local.find("\ng0.95,8.5,2,"), std::string::npos) << local;
}

TEST(SweepCli, CollectNamesMissingCellsAndBadFilesAreRefused) {
  const std::string dir = testing::tempDir("sweepbad");
  testing::writeText(dir + "/s.yaml", kSweep);
  auto r = runBiped("sweep " + dir + "/s.yaml --out " + dir + "/part --index 1");
  ASSERT_EQ(r.code, 0) << r.out;
  r = runBiped("sweep --collect " + dir + "/part");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("cells not done yet: 0, 2, 3"), std::string::npos) << r.out;
  r = runBiped("sweep " + dir + "/s.yaml --out " + dir + "/part --index 4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("cell index 4 out of range [0, 4)"), std::string::npos) << r.out;
  testing::writeText(dir + "/bad.yaml", std::string(kSweep) + "thread: 3\n");
  r = runBiped("sweep " + dir + "/bad.yaml --count");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("unknown key 'thread' (did you mean 'threads'?)"), std::string::npos) << r.out;
  testing::writeText(dir + "/bad2.yaml", "model: models/paper_biped.yaml\nconfigs:\n  - {name: x, set: {learning.gamam: 0.9}}\nseeds: 1\n");
  r = runBiped("sweep " + dir + "/bad2.yaml --count");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("gamam"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace biped
