#include "biped/learn/q_policy.h"

#include <cmath>

#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "io/yaml_fields.h"
#include "biped/learn/estimator.h"
#include "biped/learn/train_config.h"
#include "biped/model/model_yaml.h"

namespace biped::learn {

PolicyFit checkPolicyFit(const Policy& policy, const std::string& source, const BipedModel& model,
                         double dt) {
  PolicyFit fit;
  using io::formatDouble;
  if (std::fabs(policy.info.dt - dt) > 1e-9 * std::max(1.0, dt)) {
    fit.refusal = source + ": the policy was trained at control period dt = " +
                  formatDouble(policy.info.dt) + " s and cannot run at dt = " + formatDouble(dt) +
                  " s (its actions are held for its own dt); run it at dt = " +
                  formatDouble(policy.info.dt) + " s or retrain";
    fit.dt_mismatch = true;
    return fit;
  }
  double max1 = 0, max2 = 0;
  for (const auto& a : policy.table.actions()) {
    max1 = std::max(max1, std::fabs(a[0]));
    max2 = std::max(max2, std::fabs(a[1]));
  }
  if (max2 > 0 && model.knee.torque_limit <= 0) {
    fit.refusal = source + ": the policy commands knee torques up to " + formatDouble(max2) +
                  " N m but this model's knee is passive (knee.torque_limit = 0)";
    return fit;
  }
  if (max1 > 0 && model.ankle.torque_limit <= 0) {
    fit.refusal = source + ": the policy commands ankle torques but this model's ankle is passive "
                           "(ankle.torque_limit = 0)";
    return fit;
  }
  if (max1 > model.ankle.torque_limit + 1e-12)
    fit.warnings.push_back(source + ": ankle torque levels up to " + formatDouble(max1) +
                           " N m exceed this model's ankle.torque_limit " +
                           formatDouble(model.ankle.torque_limit) + " N m and will be clamped");
  if (max2 > model.knee.torque_limit + 1e-12)
    fit.warnings.push_back(source + ": knee torque levels up to " + formatDouble(max2) +
                           " N m exceed this model's knee.torque_limit " +
                           formatDouble(model.knee.torque_limit) + " N m and will be clamped");
  if (policy.info.model_hash != modelHashHex(model)) {
    BipedModel trained;
    bool parsed = true;
    try {
      trained = parseModel(policy.info.model_yaml, source + " (training model)");
    } catch (const InputError&) {
      parsed = false;
    }
    std::string msg = source + ": running on a model that differs from the training model (hash " +
                      policy.info.model_hash + " vs " + modelHashHex(model) + ")";
    if (parsed) {
      fit.differing_fields = differingFields(trained, model);
      if (fit.differing_fields.empty()) {
        msg += " in its phase schedule";
      } else {
        msg += " in";
        for (size_t i = 0; i < fit.differing_fields.size(); ++i) {
          const auto& f = fit.differing_fields[i];
          msg += (i ? ", " : " ") + f + " (" + formatDouble(fieldValue(trained, f)) + " -> " +
                 formatDouble(fieldValue(model, f)) + ")";
        }
      }
    }
    // A table trained on random trunk masses covers a range of them: say so.
    if (parsed && fit.differing_fields == std::vector<std::string>{"trunk.mass"} &&
        !policy.info.config_yaml.empty()) {
      try {
        const TrainConfig c = parseTrainConfig(policy.info.config_yaml, source);
        if (c.random_mass) {
          const bool inside = model.trunk.mass >= c.mass_min - 1e-12 && model.trunk.mass <= c.mass_max + 1e-12;
          msg += "; it was trained on random trunk masses in [" + formatDouble(c.mass_min) + ", " +
                 formatDouble(c.mass_max) + "] kg, " + (inside ? "which include" : "which do not include") +
                 " this one";
        }
      } catch (const InputError&) {
      }
    }
    fit.warnings.push_back(msg);
  }
  return fit;
}

std::unique_ptr<Controller> makePolicyController(const Policy& policy, const std::string& source,
                                                 std::string label) {
  auto table = std::make_shared<const QTable>(policy.table);
  if (policy.info.config_yaml.empty()) return std::make_unique<QPolicyController>(table, label);
  // Read on neutral defaults: a key a policy file predates is absent, not the
  // current default's value.
  const TrainConfig cfg = parseTrainConfig(policy.info.config_yaml, source + " (training config)", {},
                                           TrainConfig{});
  std::unique_ptr<Controller> c = std::make_unique<QPolicyController>(table, label, cfg.parabolic_readout);
  if (!cfg.estimator.active()) return c;
  const BipedModel trained = parseModel(policy.info.model_yaml, source + " (training model)");
  return std::make_unique<EstimatingController>(std::move(c), trained, policy.info.dt, cfg.estimator);
}

}  // namespace biped::learn
