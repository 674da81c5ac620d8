#pragma once
// The greedy controller of a Q-table: the cell (or, interpolating, the nodes) of the
// measured state, carried trunk mass and previous command, its best action. Shares
// the table, so clones are cheap and one table drives several plants on several
// threads; the previous command is per-controller state, reset per episode.
#include <memory>
#include <string>
#include <vector>

#include "biped/control/controller.h"
#include "biped/learn/q_table.h"
#include "biped/model/biped_model.h"

namespace biped::learn {

class QPolicyController final : public Controller {
 public:
  explicit QPolicyController(std::shared_ptr<const QTable> table, std::string label = "q-policy",
                             bool parabolic = false)
      : table_(std::move(table)), label_(std::move(label)), parabolic_(parabolic) {}
  Torque2 act(const Observation& obs) override {
    Features f;
    table_->grid().features(obs.x, obs.trunk_mass, previous_, f);
    const Torque2 u = table_->command(f, parabolic_);
    previous_ = u[0];
    return u;
  }
  void reset() override { previous_ = 0.0; }
  std::string name() const override { return label_; }
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<QPolicyController>(table_, label_, parabolic_);
  }
  const QTable& table() const { return *table_; }
  std::shared_ptr<const QTable> sharedTable() const { return table_; }

 private:
  std::shared_ptr<const QTable> table_;
  std::string label_;
  bool parabolic_ = false;  // actions.readout: parabolic
  double previous_ = 0.0;  // N m, the last ankle command (0 before the first)
};

// The controller a policy file describes: its table, behind the state estimator its
// training config names (on the policy's own training model), if any.
std::unique_ptr<Controller> makePolicyController(const Policy& policy, const std::string& source,
                                                 std::string label = "q-policy");

// What running `policy` on `model` at control period dt_s means. `refusal` non-empty:
// the policy cannot run there (dt differs, knee torques on a passive knee); warnings:
// legitimate but worth saying (the model differs from the training model, in the
// named fields; torque levels beyond the model's limits get clamped).
struct PolicyFit {
  std::string refusal;
  bool dt_mismatch = false;  // the refusal is the control period's
  std::vector<std::string> warnings;
  std::vector<std::string> differing_fields;
};
PolicyFit checkPolicyFit(const Policy& policy, const std::string& source, const BipedModel& model,
                         double dt_s);

}  // namespace biped::learn
