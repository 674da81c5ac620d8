// Sweep files as data: the cell index names the same (config, seed) everywhere, the
// resolved spec reads back to itself, the overrides reach the cell's training config,
// and a malformed file is refused naming its key. (The runs themselves: tests/cli.)
#include <gtest/gtest.h>

#include <string>

#include "biped/core/error.h"
#include "biped/sweep/sweep_spec.h"

namespace biped::sweep {
namespace {

// The model by absolute path: the tests run in the build folder.
const std::string kModel = std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml";
const std::string kSpec = "model: " + kModel + R"(
configs:
  - {name: g0.8, set: {episodes: 60, learning.gamma: 0.8}}
  - {name: g0.95, set: {episodes: 70, learning.gamma: 0.95}}
  - {name: a0.3, set: {learning.alpha.start: 0.3}}
seeds: [3, 4]
evaluate: {episodes: 4, seed: 9, plant: analytic, duration: 0.5, trunk_masses: [4, 8.5]}
threads: 2
)";

std::string errorOf(const std::string& text) {
  try {
    SweepSpec::parse(text, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepSpec, CellIndexIsConfigMajorThenSeed) {
  const SweepSpec s = SweepSpec::parse(kSpec, "s.yaml");
  ASSERT_EQ(s.cellCount(), 6u);
  // Cell i is (config i / seeds, seed i % seeds).
  EXPECT_EQ(cellConfig(s, 0).seed, 3);
  EXPECT_EQ(cellConfig(s, 1).seed, 4);
  EXPECT_EQ(cellConfig(s, 2).seed, 3);
  EXPECT_DOUBLE_EQ(cellConfig(s, 1).gamma, 0.8);
  EXPECT_DOUBLE_EQ(cellConfig(s, 2).gamma, 0.95);
  EXPECT_EQ(cellConfig(s, 3).episodes, 70);
  EXPECT_DOUBLE_EQ(cellConfig(s, 4).alpha.start, 0.3);
  // The base config's value where a cell does not override it.
  EXPECT_DOUBLE_EQ(cellConfig(s, 4).gamma, learn::TrainConfig::defaults().gamma);
}

TEST(SweepSpec, ResolvedYamlReadsBackToItself) {
  const SweepSpec s = SweepSpec::parse(kSpec, "s.yaml");
  const std::string y = s.toYaml();
  const SweepSpec back = SweepSpec::parse(y, "s.yaml");  // same name: the header line names it
  EXPECT_EQ(back.toYaml(), y);
  ASSERT_EQ(back.cellCount(), s.cellCount());
  for (size_t i = 0; i < s.cellCount(); ++i) {
    EXPECT_EQ(cellConfig(back, i).seed, cellConfig(s, i).seed);
    EXPECT_EQ(cellConfig(back, i).gamma, cellConfig(s, i).gamma);
  }
  EXPECT_EQ(back.eval_masses, (std::vector<double>{4, 8.5}));
  EXPECT_EQ(back.eval_plant, PlantKind::kAnalytic);
}

TEST(SweepSpec, MalformedFilesAreRefusedNamingTheKey) {
  EXPECT_NE(errorOf(kSpec + "thread: 3\n").find("unknown key 'thread' (did you mean 'threads'?)"),
            std::string::npos);
  EXPECT_NE(errorOf("model: " + kModel + "\nconfigs:\n  - {name: x, set: {learning.gamam: 0.9}}\nseeds: 1\n")
                .find("gamam"),
            std::string::npos);
  EXPECT_NE(errorOf("model: " + kModel + "\nseeds: 1\n").find("s.yaml"), std::string::npos);
}

}  // namespace
}  // namespace biped::sweep
