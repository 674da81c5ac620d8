#pragma once
// The robustness benchmark after the DFKI RealAIGym double-pendulum benchmark: a base
// scenario run again and again under one disturbance at a time, in six
// categories — model inaccuracy (each parameter scaled over ±25 %), velocity noise,
// torque noise, torque response (first-order lag), time delay, perturbations (body
// pushes) — each over `levels` evenly spaced levels from none to the maximum. The
// score of a category is the share of its runs that survived.
#include <cstdint>
#include <string>
#include <vector>

#include "biped/scenario/runner.h"

namespace biped::scenario {

struct RobustnessConfig {
  int levels = 21;
  uint64_t seed = 1;
  double model_range = 0.25;  // ± share for every model parameter
  // Model parameters varied one at a time. "shank.length" scales the shank's com
  // along (the mass keeps its place on the link); "trunk.mass" scales the trunk mass
  // of every phase. Parameters that are 0 in the model are skipped (and listed).
  std::vector<std::string> model_parameters = {
      "shank.length",    "shank.mass",    "shank.inertia",  "trunk.com",     "trunk.mass",
      "trunk.inertia",   "ankle.stiffness", "ankle.damping", "ankle.coulomb", "ankle.armature",
      "knee.stiffness",  "knee.damping",  "knee.coulomb",   "knee.armature"};
  double velocity_noise_max = 0.5;  // rad/s, σ on ω1, ω2 (DFKI: 0–0.5)
  double torque_noise_max = 2.0;    // N m, σ on the applied torque (DFKI: 0–2)
  double lag_max = 0.04;            // s, first-order lag time constant
  double delay_max = 0.04;          // s (DFKI: 0–0.04)
  double push_impulse_max = 2.0;    // N s, one body push per run
  double push_duration = 0.1;       // s
  double push_window_start = 1.5;   // s, pushes start uniformly in this window
  double push_window_end = 4.0;     // s
  // The largest level of category k (robustnessCategories() order); model: the range.
  double maxLevel(size_t category) const;
  // Throws InputError naming the field out of range.
  void validate(const std::string& source = "robustness config") const;
};
RobustnessConfig loadRobustnessConfig(const std::string& path, const std::vector<std::string>& sets);
RobustnessConfig robustnessConfigFromYaml(const std::string& text, const std::string& source,
                                          const std::vector<std::string>& sets);
std::string robustnessConfigYaml(const RobustnessConfig& c);

struct Trial {
  std::string category;   // model, velocity_noise, torque_noise, torque_response, time_delay, perturbation
  std::string parameter;  // model field, or the disturbance's name
  int level = 0;
  double value = 0.0;     // scale (model) or the disturbance level in `unit`
  std::string unit;
  bool survived = false;
  double balance_time = 0.0;
};

struct CategoryScore {
  std::string category;
  int successes = 0;
  int trials = 0;
  double score() const { return trials ? static_cast<double>(successes) / trials : 0.0; }
};

struct RobustnessResult {
  std::string controller;
  std::vector<Trial> trials;
  std::vector<CategoryScore> scores;  // in category order
  std::vector<std::string> skipped_parameters;
  double mean() const;  // mean of the category scores
};

// The six categories in order: name (as in tables and JSON), title, unit of the level.
struct RobustnessCategory {
  const char* name;
  const char* title;
  const char* unit;
};
const std::vector<RobustnessCategory>& robustnessCategoryInfo();
const std::vector<std::string>& robustnessCategories();  // the names

// Runs the benchmark for one controller. `model` is both the controller's and the
// plant's nominal model.
RobustnessResult runRobustness(const ScenarioSpec& base, const BipedModel& model,
                               const Controller& prototype, const std::string& controller_name,
                               const RobustnessConfig& config, int threads,
                               const RunOptions& options = {});

}  // namespace biped::scenario
