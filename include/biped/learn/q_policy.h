#pragma once
// The greedy controller of a Q-table: the cell of the measured state (and carried
// trunk mass), its best action. Shares the table, so copies are cheap and one table
// can drive several plants on several threads.
#include <memory>
#include <string>
#include <vector>

#include "biped/control/controller.h"
#include "biped/learn/q_table.h"
#include "biped/model/biped_model.h"

namespace biped::learn {

class QPolicyController final : public Controller {
 public:
  explicit QPolicyController(std::shared_ptr<const QTable> table, std::string label = "q-policy")
      : table_(std::move(table)), label_(std::move(label)) {}
  Torque2 act(const Observation& obs) override {
    return table_->actions()[table_->greedy(table_->grid().cell(obs.x, obs.trunk_mass))];
  }
  std::string name() const override { return label_; }
  std::unique_ptr<Controller> clone() const override {
    return std::make_unique<QPolicyController>(table_, label_);
  }
  const QTable& table() const { return *table_; }

 private:
  std::shared_ptr<const QTable> table_;
  std::string label_;
};

// What running `policy` on `model` at control period dt_s means. `refusal` non-empty:
// the policy cannot run there (dt differs, knee torques on a passive knee); warnings:
// legitimate but worth saying (the model differs from the training model, in the
// named fields; torque levels beyond the model's limits get clamped).
struct PolicyFit {
  std::string refusal;
  std::vector<std::string> warnings;
  std::vector<std::string> differing_fields;
};
PolicyFit checkPolicyFit(const Policy& policy, const std::string& source, const BipedModel& model,
                         double dt_s);

}  // namespace biped::learn
