// Train a tabular Q-learning balance policy on the closed-form twin with the project's
// default configuration (a shortened budget), then evaluate the greedy policy on fresh
// random starts. Prints the training budget and "success rate S over N episodes".
#include <cstdio>
#include <memory>

#include "biped/learn/evaluator.h"
#include "biped/learn/q_policy.h"
#include "biped/learn/trainer.h"
#include "biped/model/model_yaml.h"

int main() {
  const biped::BipedModel model = biped::parseModel(R"(
shank: {length: 0.2, mass: 0.5}
trunk: {length: 0.2, mass: 8.5}
ankle: {stiffness: 0.01, damping: 0.001, torque_limit: 10}
knee: {}
)", "train_evaluate model");

  biped::learn::TrainConfig config = biped::learn::TrainConfig::defaults();
  config.episodes = 20;  // 20 episodes, each after a planning sweep (the default: 400)
  config.seed = 1;
  biped::learn::Trainer trainer(config, model);
  trainer.run(config.episodes);
  const biped::learn::Policy policy = trainer.policy();
  std::printf("trained %ld episodes, %ld environment steps\n", trainer.episode(), trainer.envSteps());

  biped::learn::EvalSpec spec;
  spec.episodes = 50;
  spec.seed = 1000;       // apart from the training seed's streams
  spec.plant = biped::PlantKind::kAnalytic;
  const biped::learn::QPolicyController controller(
      std::make_shared<const biped::learn::QTable>(policy.table));
  const biped::learn::EvalResult r = biped::learn::evaluateController(model, controller, spec);
  std::printf("success rate %.2f over %ld episodes of %.0f s\n", r.success_rate, r.episodes,
              spec.duration);
  return 0;
}
