// TrainConfig::validate: the shipped configurations pass; a config built in code with a
// field out of range is refused naming that field, before any training (the Trainer
// checks what it is given, not only what the YAML reader read).
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "biped/core/error.h"
#include "biped/learn/train_checks.h"
#include "biped/learn/train_config.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"

namespace biped::learn {
namespace {

std::string errorOf(const std::function<void(TrainConfig&)>& edit) {
  TrainConfig c = TrainConfig::defaults();
  edit(c);
  try {
    c.validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(TrainConfigValidate, ShippedConfigsPass) {
  EXPECT_NO_THROW(TrainConfig::defaults().validate());
  EXPECT_NO_THROW(TrainConfig::paper().validate());
  EXPECT_NO_THROW(loadTrainConfig(std::string(BIPED_SOURCE_DIR) + "/models/training/paper.yaml").validate());
  const TrainConfig sampled = loadTrainConfig(std::string(BIPED_SOURCE_DIR) + "/models/training/sampled.yaml");
  EXPECT_NO_THROW(sampled.validate());
  EXPECT_EQ(sampled.planning.states, PlanningStates::kSampled);
  EXPECT_EQ(sampled.planning.horizon, 1);
  EXPECT_EQ(sampled.prior, Prior::kLqr);
  EXPECT_EQ(sampled.axes[0].bins, 40);
}

TEST(TrainConfigValidate, NamesTheFieldAtFault) {
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.episodes = 0; }), "training config: episodes: must be >= 1");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.gamma = 1.5; }), "training config: learning.gamma: must be in [0, 1]");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.alpha.start = -0.1; }),
            "training config: learning.alpha.start: must be in [0, 1] (0: the episodes do not update the table)");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.planning.alpha.start = 0; }),
            "training config: learning.planning.alpha.start: must be in (0, 1]");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.planning.sweeps = 0; }),
            "training config: learning.planning.sweeps: must be >= 1");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.planning.push = 1.5; }),
            "training config: learning.planning.push: must be in [0, 1]");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.ankle_levels.clear(); }),
            "training config: actions.ankle: needs at least one torque level");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.randomize.delay = {0.01, 0.005}; }),
            "training config: randomize.delay: needs 0 <= lo <= hi");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.estimator.sigma_push = -1; }),
            "training config: estimator.sigma_push: must be >= 0 N");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.estimator.gate = -1; }), "training config: estimator.gate: must be >= 0");
  EXPECT_THROW(parseTrainConfig("learning: {prior_gain: lqg}\n", "c.yaml"), InputError);
  for (const char* v : {"per_bin", "lag_margin", "mid_mass"}) {
    const TrainConfig c = parseTrainConfig(std::string("learning: {prior_gain: ") + v + "}\n", "c.yaml");
    EXPECT_STREQ(priorGainName(c.prior_gain), v);
    EXPECT_EQ(parseTrainConfig(trainConfigToYaml(c), "c.yaml").prior_gain, c.prior_gain);
  }
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.check.amplitude_weight = -0.5; }),
            "training config: check.amplitude_weight: must be >= 0");
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.plant_options.substep = 0; }).rfind("training config: plant_options", 0), 0u);
  EXPECT_EQ(errorOf([](TrainConfig& c) { c.axes[2].bins = 0; }).rfind("training config: state.mode3:", 0), 0u);
}

// The config file's words map to the enums and back; a word outside the set is refused
// naming the key and the accepted words.
TEST(TrainConfigValidate, ChoicesReadAsEnumsAndWriteBack) {
  const TrainConfig c = parseTrainConfig(
      "plant: simbody\nlearning: {prior: none, prior_gain: mid_mass, alpha: {shape: linear}}\n"
      "estimator: {kind: kalman}\n", "c.yaml");
  EXPECT_EQ(c.plant, PlantKind::kSimbody);
  EXPECT_EQ(c.estimator.kind, EstimatorKind::kKalman);
  EXPECT_EQ(c.prior, Prior::kNone);
  EXPECT_EQ(c.prior_gain, PriorGain::kMidMass);
  EXPECT_EQ(c.alpha.shape, ScheduleShape::kLinear);
  EXPECT_TRUE(TrainConfig::defaults().parabolic_readout);  // the recipe reads between the levels
  EXPECT_FALSE(TrainConfig::paper().parabolic_readout);    // the paper's table commands its levels
  EXPECT_FALSE(parseTrainConfig("actions: {readout: greedy}\n", "c.yaml").parabolic_readout);
  EXPECT_EQ(trainConfigToYaml(parseTrainConfig(trainConfigToYaml(c), "c.yaml")), trainConfigToYaml(c));
  for (const char* bad : {"plant: twin\n", "learning: {prior: lqg}\n", "learning: {epsilon: {shape: cubic}}\n",
                          "estimator: {kind: ekf}\n", "actions: {readout: cubic}\n",
                          "learning: {planning: {push: 2}}\n"}) {
    SCOPED_TRACE(bad);
    try {
      parseTrainConfig(bad, "c.yaml");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("c.yaml:1:"), std::string::npos) << e.what();
    }
  }
}

TEST(TrainConfigValidate, TheTrainerRefusesABadConfigBuiltInCode) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  TrainConfig c = TrainConfig::defaults();
  c.max_steps = 0;
  EXPECT_THROW(Trainer(c, m), InputError);
}

// The training warnings come from the library: none for the default on the paper's
// model; delay x lag ranges no LQR survives are named by their config keys.
TEST(TrainChecks, WarnsOfDelayAndLagRangesTheModelsLqrCannotBalance) {
  const BipedModel m = loadModel(std::string(BIPED_SOURCE_DIR) + "/models/paper_biped.yaml");
  TrainConfig c = adaptToModel(TrainConfig::defaults(), m);
  EXPECT_TRUE(trainingWarnings(c, m).empty());
  c.randomize.delay = {0.0, 0.2};
  c.randomize.lag = {0.0, 0.5};
  const std::vector<std::string> w = trainingWarnings(c, m);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].rfind("randomize: ", 0), 0u) << w[0];
  EXPECT_NE(w[0].find("delay [0, 0.2] s, lag [0, 0.5] s"), std::string::npos) << w[0];
}

}  // namespace
}  // namespace biped::learn
