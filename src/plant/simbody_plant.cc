// Debian's libsimbody is built without NDEBUG and StateImpl.h changes class layout
// with it: code compiled with NDEBUG against it crashes in realizeTopology.
#ifdef NDEBUG
#error "simbody_plant.cc must not be compiled with NDEBUG (Debian Simbody ABI, NOTES.md §2)"
#endif

#include "biped/plant/simbody_plant.h"

#include <Simbody.h>

#include <cmath>
#include <string>

#include "biped/io/error.h"

namespace biped {

namespace {

// Spring, damper and smoothed Coulomb friction on one pin mobilizer's (q, u).
class JointPassiveForce : public SimTK::Force::Custom::Implementation {
 public:
  JointPassiveForce(const SimTK::MobilizedBody& mobod, const JointParams& j)
      : mobod_(mobod), j_(j) {}

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override {
    const double q = mobod_.getOneQ(s, SimTK::MobilizerQIndex(0));
    const double u = mobod_.getOneU(s, SimTK::MobilizerUIndex(0));
    const double tau = -j_.stiffness * q - j_.damping * u -
                       j_.coulomb * std::tanh(u / j_.coulomb_velocity);
    mobod_.applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), tau, mobilityForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    const double q = mobod_.getOneQ(s, SimTK::MobilizerQIndex(0));
    return 0.5 * j_.stiffness * q * q;
  }

 private:
  SimTK::MobilizedBody mobod_;
  JointParams j_;
};

// A horizontal force at a station of a body, read from a value the plant owns. The
// plant invalidates the Dynamics stage whenever it changes the value.
class BodyPointForce : public SimTK::Force::Custom::Implementation {
 public:
  BodyPointForce(const SimTK::MobilizedBody& mobod, double station_y, const double* fx)
      : mobod_(mobod), station_y_(station_y), fx_(fx) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    if (*fx_ == 0.0) return;
    mobod_.applyForceToBodyPoint(s, SimTK::Vec3(0, station_y_, 0), SimTK::Vec3(*fx_, 0, 0),
                                 bodyForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  SimTK::MobilizedBody mobod_;
  double station_y_;
  const double* fx_;
};

SimTK::MassProperties linkMassProperties(double mass, double com, double inertia_com,
                                         double extra_axis_inertia) {
  // Simbody refuses a body with inertia but no mass; 1e-12 kg changes nothing measurable.
  if (mass == 0 && (inertia_com > 0 || extra_axis_inertia > 0)) mass = 1e-12;
  const SimTK::Vec3 p_BC(0, com, 0);
  // Planar motion about Z: only Izz matters; Ixx = Iyy = Izz keeps the inertia valid.
  SimTK::Inertia I_B = SimTK::Inertia(inertia_com) + SimTK::Inertia::pointMassAt(p_BC, mass) +
                       SimTK::Inertia(extra_axis_inertia);
  return SimTK::MassProperties(mass, p_BC, I_B);
}

}  // namespace

struct SimbodyPlant::Impl {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Pin shank, trunk;
  SimTK::MobilizedBody::Pin knee_rotor;  // present only with knee armature
  SimTK::Force::MobilityDiscreteForce ankle_motor, knee_motor;
  std::unique_ptr<SimTK::Integrator> integ;
  PlantOptions options;
  double trunk_mass = 0.0;
  double trunk_com = 0.0, trunk_inertia = 0.0;
  long mass_changes = 0;
  Torque2 tau = Torque2::Zero();
  double body_force = 0.0;  // N, read by BodyPointForce

  Impl(const BipedModel& m, const PlantOptions& opt) : options(opt) {
    using namespace SimTK;
    Force::Gravity(forces, matter, -YAxis, m.gravity);
    // F frame turned π about Y: its z axis is −Z_G, so positive q tips +y toward +x.
    const Transform X_GF(Rotation(Pi, YAxis), Vec3(0));
    Body::Rigid shank_body(
        linkMassProperties(m.shank.mass, m.shank.com, m.shank.inertia, m.ankle.armature));
    shank = MobilizedBody::Pin(matter.Ground(), X_GF, shank_body, Transform());
    trunk_mass = m.initialTrunkMass();
    trunk_com = m.trunk.com;
    trunk_inertia = m.trunk.inertia;
    Body::Rigid trunk_body(linkMassProperties(trunk_mass, trunk_com, trunk_inertia, 0.0));
    trunk = MobilizedBody::Pin(shank, Transform(Vec3(0, m.shank.length, 0)), trunk_body,
                               Transform());
    Force::Custom(forces, new JointPassiveForce(shank, m.ankle));
    Force::Custom(forces, new JointPassiveForce(trunk, m.knee));
    Force::Custom(forces, new BodyPointForce(trunk, m.trunk.com, &body_force));
    ankle_motor = Force::MobilityDiscreteForce(forces, shank, 0.0);
    knee_motor = Force::MobilityDiscreteForce(forces, trunk, 0.0);
    if (m.knee.armature > 0) {
      // Reflected rotor inertia on the knee, ½ a (θ̇2 − θ̇1)²: a massless rotor whose
      // angle is tied to the knee angle. It is pinned to Ground, not to the shank: on
      // the shank its absolute rate would be θ̇2 and it would add ½ a θ̇2² instead.
      Body::Rigid rotor(linkMassProperties(0.0, 0.0, m.knee.armature, 0.0));
      knee_rotor = MobilizedBody::Pin(matter.Ground(), X_GF, rotor, Transform());
      Vector coeff(3);
      coeff[0] = 1.0;
      coeff[1] = -1.0;
      coeff[2] = 0.0;
      std::vector<MobilizedBodyIndex> bodies{knee_rotor.getMobilizedBodyIndex(),
                                             trunk.getMobilizedBodyIndex()};
      std::vector<MobilizerQIndex> coords{MobilizerQIndex(0), MobilizerQIndex(0)};
      Constraint::CoordinateCoupler(matter, new Function::Linear(coeff), bodies, coords);
    }
    system.realizeTopology();
    makeIntegrator();
    SimTK::State s = system.getDefaultState();
    integ->initialize(s);
  }

  void makeIntegrator() {
    using namespace SimTK;
    if (options.integrator == "rkm") {
      integ = std::make_unique<RungeKuttaMersonIntegrator>(system);
    } else if (options.integrator == "rkf") {
      integ = std::make_unique<RungeKuttaFeldbergIntegrator>(system);
    } else if (options.integrator == "rk3") {
      integ = std::make_unique<RungeKutta3Integrator>(system);
    } else if (options.integrator == "rk2") {
      integ = std::make_unique<RungeKutta2Integrator>(system);
    } else {
      throw InputError("unknown Simbody integrator '" + options.integrator +
                       "' (expected rkm, rkf, rk3 or rk2)");
    }
    if (options.fixed_step > 0) integ->setFixedStepSize(options.fixed_step);
    integ->setAccuracy(options.accuracy);
    integ->setConstraintTolerance(std::min(1e-8, options.accuracy));
    integ->setAllowInterpolation(false);
    integ->setReturnEveryInternalStep(false);
  }

  void setQU(SimTK::State& s, const State4& x) const {
    shank.setOneQ(s, SimTK::MobilizerQIndex(0), x[0]);
    trunk.setOneQ(s, SimTK::MobilizerQIndex(0), x[1] - x[0]);
    shank.setOneU(s, SimTK::MobilizerUIndex(0), x[2]);
    trunk.setOneU(s, SimTK::MobilizerUIndex(0), x[3] - x[2]);
    if (knee_rotor.isInSubsystem()) {
      knee_rotor.setOneQ(s, SimTK::MobilizerQIndex(0), x[1] - x[0]);
      knee_rotor.setOneU(s, SimTK::MobilizerUIndex(0), x[3] - x[2]);
    }
  }

  State4 getX(const SimTK::State& s) const {
    const double q1 = shank.getOneQ(s, SimTK::MobilizerQIndex(0));
    const double q2 = trunk.getOneQ(s, SimTK::MobilizerQIndex(0));
    const double u1 = shank.getOneU(s, SimTK::MobilizerUIndex(0));
    const double u2 = trunk.getOneU(s, SimTK::MobilizerUIndex(0));
    State4 x;
    x << q1, q1 + q2, u1, u1 + u2;
    return x;
  }

  // Mass cannot live in the State (simbody #685): change the default mass properties,
  // realize the topology again and carry t, q, u (rates stay continuous: the carried
  // mass changes, not the joint velocities) and the motor torques into the new state.
  void setTrunkMass(double mass) {
    if (mass == trunk_mass) return;
    const SimTK::State old = integ->getState();
    trunk.setDefaultMassProperties(linkMassProperties(mass, trunk_com, trunk_inertia, 0.0));
    system.realizeTopology();
    SimTK::State s = system.getDefaultState();
    s.setTime(old.getTime());
    s.updQ() = old.getQ();
    s.updU() = old.getU();
    ankle_motor.setMobilityForce(s, tau[0]);
    knee_motor.setMobilityForce(s, tau[1]);
    integ->initialize(s);
    trunk_mass = mass;
    ++mass_changes;
  }
};

SimbodyPlant::SimbodyPlant(const BipedModel& model, const PlantOptions& options)
    : model_(model), impl_(std::make_unique<Impl>(model, options)) {
  schedule_ = MassSchedule::fromModel(model_);
}

SimbodyPlant::~SimbodyPlant() = default;

void SimbodyPlant::reset(double t_s, const State4& x) {
  impl_->setTrunkMass(schedule_.massAt(t_s, x[0], x[1]));
  // A full initialize (≈ 0.1 ms), not reinitialize(): the error-controlled integrator
  // would otherwise carry its step-size guess over from the previous episode, and an
  // episode's result would depend on which episodes the same plant ran before (and so
  // on the number of threads of an evaluation).
  SimTK::State s = impl_->integ->getState();
  s.setTime(t_s);
  impl_->setQU(s, x);
  impl_->integ->initialize(s);
}

Torque2 SimbodyPlant::step(const Torque2& tau_in, double dt) {
  const Torque2 tau = clampTorque(tau_in);
  const double t0 = time();
  const State4 x0 = state();
  impl_->setTrunkMass(schedule_.massAt(t0, x0[0], x0[1]));
  impl_->tau = tau;
  SimTK::State& s = impl_->integ->updAdvancedState();
  impl_->ankle_motor.setMobilityForce(s, tau[0]);
  impl_->knee_motor.setMobilityForce(s, tau[1]);
  const double t_next = t0 + dt;
  while (impl_->integ->getTime() < t_next) {
    const auto status = impl_->integ->stepTo(t_next);
    if (status == SimTK::Integrator::EndOfSimulation ||
        status == SimTK::Integrator::StartOfContinuousInterval) {
      if (impl_->integ->getTime() < t_next && impl_->integ->isSimulationOver())
        throw SimulationError("simbody plant: integrator stopped at t = " +
                              std::to_string(impl_->integ->getTime()) + " s: " +
                              SimTK::Integrator::getTerminationReasonString(
                                  impl_->integ->getTerminationReason()));
    }
  }
  if (!state().allFinite())
    throw SimulationError("simbody plant: state became non-finite at t = " +
                          std::to_string(time()) + " s");
  return tau;
}

void SimbodyPlant::setBodyForce(double fx_N) {
  if (fx_N == impl_->body_force) return;
  impl_->body_force = fx_N;
  impl_->integ->updAdvancedState().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

double SimbodyPlant::time() const { return impl_->integ->getTime(); }
State4 SimbodyPlant::state() const { return impl_->getX(impl_->integ->getState()); }
double SimbodyPlant::trunkMass() const { return impl_->trunk_mass; }
long SimbodyPlant::massChanges() const { return impl_->mass_changes; }

double SimbodyPlant::energy() const {
  const SimTK::State& s = impl_->integ->getState();
  impl_->system.realize(s, SimTK::Stage::Dynamics);
  return impl_->system.calcEnergy(s);
}

State4 SimbodyPlant::derivative(const State4& x, const Torque2& tau_in) const {
  const Torque2 tau = clampTorque(tau_in);
  SimTK::State s = impl_->integ->getState();
  impl_->setQU(s, x);
  impl_->ankle_motor.setMobilityForce(s, tau[0]);
  impl_->knee_motor.setMobilityForce(s, tau[1]);
  impl_->system.realize(s, SimTK::Stage::Position);
  if (impl_->knee_rotor.isInSubsystem()) impl_->system.project(s, 1e-12);
  impl_->system.realize(s, SimTK::Stage::Acceleration);
  const double a1 = impl_->shank.getOneUDot(s, SimTK::MobilizerUIndex(0));
  const double a2 = impl_->trunk.getOneUDot(s, SimTK::MobilizerUIndex(0));
  State4 d;
  d << x[2], x[3], a1, a1 + a2;
  return d;
}

}  // namespace biped
