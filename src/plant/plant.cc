#include "biped/plant/plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "biped/core/error.h"
#include "biped/plant/actuator.h"
#include "biped/plant/analytic_plant.h"
#include "biped/plant/simbody_plant.h"

namespace biped {

Torque2 Plant::clampTorque(const Torque2& tau) const {
  const double l1 = model().ankle.torque_limit, l2 = model().knee.torque_limit;
  return Torque2(std::clamp(tau[0], -l1, l1), std::clamp(tau[1], -l2, l2));
}

void PlantOptions::validate(const std::string& source) const {
  auto fail = [&](const std::string& key, const std::string& what) {
    throw InputError(source + ": " + key + ": " + what);
  };
  const auto& names = integrators();
  if (std::find(names.begin(), names.end(), integrator) == names.end()) {
    std::string list;
    for (size_t i = 0; i < names.size(); ++i)
      list += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    fail("integrator", "'" + integrator + "' (expected " + list + ")");
  }
  // Simbody's integrators assert on an accuracy >= 1.
  if (!(accuracy >= 1e-14 && accuracy <= 0.5)) fail("accuracy", "must be in [1e-14, 0.5]");
  if (!(fixed_step >= 0) || !std::isfinite(fixed_step)) fail("fixed_step", "must be >= 0 s");
  if (!(substep > 0) || !std::isfinite(substep)) fail("substep", "must be > 0 s");
}

const std::vector<std::string>& PlantOptions::integrators() {
  static const std::vector<std::string> names = {"vern7", "dp5", "rkm", "rkf", "rk3", "rk2"};
  return names;
}

const char* plantKindName(PlantKind kind) { return kind == PlantKind::kSimbody ? "simbody" : "analytic"; }

PlantKind plantKindFrom(const std::string& word, const std::string& where) {
  if (word == "simbody") return PlantKind::kSimbody;
  if (word == "analytic") return PlantKind::kAnalytic;
  throw InputError(where + ": unknown plant '" + word + "' (expected simbody or analytic)");
}

std::unique_ptr<Plant> makePlant(PlantKind kind, const BipedModel& model, const PlantOptions& options) {
  options.validate();
  model.validate();
  const ActuationParams act = modelActuation(model);
  act.validate("model");
  std::unique_ptr<Plant> p;
  if (kind == PlantKind::kSimbody) p = std::make_unique<SimbodyPlant>(model, options);
  else p = std::make_unique<AnalyticPlant>(model, options);
  if (act.any()) return std::make_unique<ActuatedPlant>(std::move(p), act);
  return p;
}

}  // namespace biped
