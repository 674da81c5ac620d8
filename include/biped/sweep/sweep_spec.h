#pragma once
// A sweep: a list of training configurations (named sets of overrides on a base
// training config) × seeds, each cell trained and then evaluated. Cell i is
// (config i / seeds, seed i % seeds), so `--index I` from a job array names the same
// cell on every machine.
#include <string>
#include <vector>

#include "biped/plant/plant.h"
#include "biped/learn/train_config.h"
#include "biped/model/biped_model.h"

namespace biped::sweep {

struct ConfigCell {
  std::string name;
  std::vector<std::string> overrides;  // PATH=VALUE on the training config
};

struct SweepSpec {
  std::string source;             // the sweep file, for messages
  std::string model_path;         // model YAML
  std::vector<std::string> model_overrides;
  std::string config_path;        // base training config ("" = the defaults)
  std::vector<ConfigCell> configs;
  std::vector<long> seeds;
  long eval_episodes = 200;
  long eval_seed = 1000;
  PlantKind eval_plant = PlantKind::kSimbody;
  double eval_duration = 10.0;    // s
  std::vector<double> eval_masses;  // kg; empty: the model's own schedule
  int threads = 2;                // local run

  size_t cellCount() const { return configs.size() * seeds.size(); }
  // Throws InputError naming the file and key on anything malformed.
  static SweepSpec load(const std::string& path);
  static SweepSpec parse(const std::string& text, const std::string& source);
  std::string toYaml() const;  // resolved, re-readable
};

// The model and the fully resolved training config of one cell.
BipedModel cellModel(const SweepSpec& s);
learn::TrainConfig cellConfig(const SweepSpec& s, size_t index);

}  // namespace biped::sweep
