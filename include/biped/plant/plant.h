#pragma once
// The plant interface: the stance leg as something a controller drives one control
// step at a time. A plant owns its mutable state (time, angles, rates, carried trunk
// mass); the model it was built from is immutable. A plant never knows which
// controller drives it.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "biped/model/biped_model.h"
#include "biped/model/mass_schedule.h"

namespace biped {

// x = (θ1, θ2, ω1, ω2): absolute angles from upright (rad) and their rates (rad/s).
using State4 = Eigen::Matrix<double, 4, 1>;
// τ = (τ1 ankle, τ2 knee), N m.
using Torque2 = Eigen::Matrix<double, 2, 1>;

struct PlantOptions {
  // "vern7" (both plants): Verner's 7(6) Runge–Kutta pair, error-controlled, in equal
  // substeps per control step (one near upright: 10 derivative evaluations; on the twin,
  // unequal ones where the model has Coulomb friction). "dp5"
  // (both plants): Dormand–Prince 5(4), the same control, 7 evaluations a substep, for
  // smooth models only (its estimate misses the Coulomb friction's steep crossing). Or
  // "rkm" (Runge-Kutta-Merson), "rkf" (Runge-Kutta-Feldberg), "rk3", "rk2": Simbody's
  // own integrators on the Simbody plant, and the twin's fixed-step RK4 at `substep`
  // (any of these names) on the analytic plant.
  // Errors and costs: BENCHMARKS.md (tests/bench/bench_plant.cc).
  std::string integrator = "vern7";
  // Error tolerance of the error-controlled integrators: vern7's and dp5's RMS norm of the
  // estimated local error over tol (1 + |y|) per substep; Simbody's relative accuracy.
  double accuracy = 1e-5;
  double fixed_step = 0.0;  // s; > 0 makes Simbody's own integrator fixed-step
  // s, the twin's largest integration step: RK4's fixed step; vern7 and dp5 take at
  // least ceil(dt / substep) substeps (20 ms: one, as near upright vern7 needs no
  // more). Not used by the Simbody plant.
  double substep = 0.02;
  // Throws InputError naming the option out of range.
  void validate(const std::string& source = "plant options") const;
  // Every accepted `integrator` name (what validate, the CLI and the config readers take).
  static const std::vector<std::string>& integrators();
};

class Plant {
 public:
  virtual ~Plant() = default;

  // Sets time and state; the trunk mass is set from the schedule at (t, x).
  virtual void reset(double t_s, const State4& x) = 0;
  // Holds the motor torque `tau`, clamped to the joints' torque limits, for dt
  // seconds, landing exactly on t + dt. The schedule's mass at the step's start
  // applies for the whole step. Returns the torque actually applied. Throws
  // SimulationError if the state becomes non-finite or the integrator fails.
  virtual Torque2 step(const Torque2& tau, double dt_s) = 0;

  virtual double time() const = 0;
  virtual State4 state() const = 0;
  virtual double trunkMass() const = 0;
  // Kinetic + gravitational + spring energy at the current state, J.
  virtual double energy() const = 0;
  // Continuous-time dynamics dx/dt at state x and torque tau (clamped), with the
  // current trunk mass; does not advance the plant.
  virtual State4 derivative(const State4& x, const Torque2& tau) const = 0;

  virtual const BipedModel& model() const = 0;
  virtual std::string name() const = 0;

  // A horizontal force on the body (the trunk's centre of mass), N, positive toward
  // +x; held until changed (pushes and shoves). Zero after construction.
  virtual void setBodyForce(double fx_N) = 0;

  // Replaces the trunk-mass schedule (default: the model's phase section).
  virtual void setSchedule(const MassSchedule& s) { schedule_ = s; }
  const MassSchedule& schedule() const { return schedule_; }

  // The motor torque after the joints' limits (a limit of 0 means no motor).
  Torque2 clampTorque(const Torque2& tau) const;

 protected:
  MassSchedule schedule_;
};

// The plant backends: the closed-form twin and Simbody (the reference).
enum class PlantKind { kAnalytic, kSimbody };
const char* plantKindName(PlantKind kind);  // "analytic" | "simbody", as files and flags write it
// The backend a file's or a caller's word names; InputError naming `where` otherwise.
PlantKind plantKindFrom(const std::string& word, const std::string& where = "plant");

// The plant of `kind`, wrapped in an ActuatedPlant (plant/actuator.h) when the model's
// joints have a delay. Throws InputError on a negative delay (identification may report
// one; a plant cannot).
std::unique_ptr<Plant> makePlant(PlantKind kind, const BipedModel& model, const PlantOptions& options = {});

}  // namespace biped
