#pragma once
// The reference plant: the stance leg as a Simbody multibody system. Ground → pin
// (ankle) → shank → pin (knee) → trunk, gravity −Y, motion in the X–Y plane. Pin
// frames are turned so that each mobilizer's q is the joint angle positive toward
// +x (q1 = θ1, q2 = θ2 − θ1). Simbody headers stay inside the .cc (pimpl), so the
// rest of the project compiles without them.
#include <memory>

#include "biped/plant/plant.h"

namespace biped {

class SimbodyPlant final : public Plant {
 public:
  SimbodyPlant(const BipedModel& model, const PlantOptions& options = {});
  ~SimbodyPlant() override;

  void reset(double t_s, const State4& x) override;
  Torque2 step(const Torque2& tau, double dt_s) override;
  double time() const override;
  State4 state() const override;
  double trunkMass() const override;
  double energy() const override;
  State4 derivative(const State4& x, const Torque2& tau) const override;
  const BipedModel& model() const override { return model_; }
  std::string name() const override { return "simbody"; }
  void setBodyForce(double fx_N) override;

  // Trunk-mass changes applied so far (simbody #685: each needs a system built for the
  // new mass; vern7 keeps the systems it built and reuses them for masses seen before).
  long massChanges() const;
  // Simbody systems this plant built (the first one included): massChanges() + 1 with
  // Simbody's own integrators; with vern7 only those for (model, mass) pairs that no
  // earlier plant or step of the same thread built (a per-thread pool keeps them).
  long systemsBuilt() const;
  // Derivative evaluations of vern7 so far (0 with Simbody's own integrators).
  long evaluations() const;

 private:
  struct Impl;
  BipedModel model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace biped
