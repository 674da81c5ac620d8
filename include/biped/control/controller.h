#pragma once
// The controller interface: from what the robot measures to the motor torques it
// commands. A controller never knows which plant it runs on.
#include <memory>
#include <string>

#include "biped/plant/plant.h"

namespace biped {

struct Observation {
  double t = 0.0;            // s
  State4 x = State4::Zero(); // measured (θ1, θ2, ω1, ω2)
  double trunk_mass = 0.0;   // kg carried by the stance leg (the robot knows its phase)
};

// Controllers are values: a batch of runs builds one checked prototype and clones it
// per worker thread (a clone shares immutable data such as a policy's table, and has
// its own internal state: previous commands, estimates).
class Controller {
 public:
  virtual ~Controller() = default;
  virtual Torque2 act(const Observation& obs) = 0;  // commanded torque, N m
  virtual void reset() {}                           // before each episode
  virtual std::string name() const = 0;
  // An independent copy in the state a fresh reset() leaves.
  virtual std::unique_ptr<Controller> clone() const = 0;
};

// Commands zero torque.
class ZeroController final : public Controller {
 public:
  Torque2 act(const Observation&) override { return Torque2::Zero(); }
  std::string name() const override { return "none"; }
  std::unique_ptr<Controller> clone() const override { return std::make_unique<ZeroController>(); }
};

}  // namespace biped
