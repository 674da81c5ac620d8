// Debian's libsimbody is built without NDEBUG and StateImpl.h changes class layout
// with it: code compiled with NDEBUG against it crashes in realizeTopology.
#ifdef NDEBUG
#error "simbody_plant.cc must not be compiled with NDEBUG (Debian Simbody ABI, NOTES.md §2)"
#endif

// The reference plant. Where the time goes (measured, docs/benchmarks.md): one Simbody
// derivative evaluation (realize through Dynamics + the forward-dynamics operator) is
// ~70 000 instructions whatever the forces, so the cost of a control step is the
// number of evaluations. Two ways to integrate:
// - "vern7" (default): Verner's 7(6) pair over Simbody's accelerations, in equal
//   substeps per control step (one near upright: 10 evaluations), error-controlled;
//   a trunk-mass change switches to a Simbody system built for that mass, kept for
//   reuse (simbody #685: mass lives in the topology), instead of rebuilding one.
// - "rkm", "rkf", "rk3", "rk2": Simbody's own integrators, exactly as before vern7
//   (RKM at accuracy 1e-5 takes ~18 evaluations per control step under a policy's
//   switching torque; each mass change rebuilds the topology and re-initializes).
#include "biped/plant/simbody_plant.h"

#include <Simbody.h>

#include <cmath>
#include <cstdio>
#include <list>
#include <string>

#include "biped/io/csv.h"
#include "biped/io/error.h"
#include "plant/verner7.h"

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

// A horizontal force at a station of a body, read from a value its system owns. The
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

// Systems kept per thread for reuse (vern7): a batch of runs of one scenario meets the
// same trunk masses in every run; the least recently used beyond this are dropped.
constexpr size_t kSystemPool = 256;

}  // namespace

// The leg as one Simbody system, built for one trunk mass.
struct LegSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimTK::MobilizedBody::Pin shank, trunk;
  SimTK::MobilizedBody::Pin knee_rotor;  // present only with knee armature
  SimTK::Force::MobilityDiscreteForce ankle_motor, knee_motor;
  double trunk_mass = 0.0;
  double trunk_com = 0.0, trunk_inertia = 0.0;
  uint64_t model_key = 0;   // modelHash() of the model it was built from
  double body_force = 0.0;  // N, read by its BodyPointForce
  SimTK::State state;       // vern7: the plant's state lives here
  // Scratch of the derivative evaluation (no allocation per evaluation).
  SimTK::Vector udot;
  SimTK::Vector_<SimTK::SpatialVec> a_gb;

  LegSystem(const BipedModel& m, double mass) : trunk_mass(mass), model_key(modelHash(m)) {
    using namespace SimTK;
    Force::Gravity(forces, matter, -YAxis, m.gravity);
    // F frame turned π about Y: its z axis is −Z_G, so positive q tips +y toward +x.
    const Transform X_GF(Rotation(Pi, YAxis), Vec3(0));
    Body::Rigid shank_body(
        linkMassProperties(m.shank.mass, m.shank.com, m.shank.inertia, m.ankle.armature));
    shank = MobilizedBody::Pin(matter.Ground(), X_GF, shank_body, Transform());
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
    state = system.getDefaultState();
    system.realize(state, Stage::Instance);
  }

  bool constrained() const { return knee_rotor.isInSubsystem(); }

  void setQU(SimTK::State& s, const State4& x) const {
    shank.setOneQ(s, SimTK::MobilizerQIndex(0), x[0]);
    trunk.setOneQ(s, SimTK::MobilizerQIndex(0), x[1] - x[0]);
    shank.setOneU(s, SimTK::MobilizerUIndex(0), x[2]);
    trunk.setOneU(s, SimTK::MobilizerUIndex(0), x[3] - x[2]);
    if (constrained()) {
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

  // dy/dt at y = (q, u) with the motor torques and body force already in `state`:
  // Simbody realizes kinematics and forces (through Dynamics) and its forward-dynamics
  // operator gives u̇ (the same articulated-body recursion realize(Acceleration) runs,
  // constraints included when the knee has a rotor). Time is not touched: no force
  // of the leg depends on it, and leaving it keeps the Time stage valid.
  template <int N>
  void derivative(const double* y, double* dydt) {
    constexpr int nq = N / 2;
    SimTK::Vector& q = state.updQ();
    for (int i = 0; i < nq; ++i) q[i] = y[i];
    SimTK::Vector& u = state.updU();
    for (int i = 0; i < nq; ++i) u[i] = y[nq + i];
    system.realize(state, SimTK::Stage::Dynamics);
    const SimTK::Vector& qdot = state.getQDot();
    for (int i = 0; i < nq; ++i) dydt[i] = qdot[i];
    const SimTK::Vector& f_mob = system.getMobilityForces(state, SimTK::Stage::Dynamics);
    const auto& f_body = system.getRigidBodyForces(state, SimTK::Stage::Dynamics);
    if (N == 4) matter.calcAccelerationIgnoringConstraints(state, f_mob, f_body, udot, a_gb);
    else matter.calcAcceleration(state, f_mob, f_body, udot, a_gb);
    for (int i = 0; i < nq; ++i) dydt[nq + i] = udot[i];
  }
};

// Finished plants and mass changes hand their systems here; a plant needing a system
// for (model, mass) takes one back instead of building it (~1e6 instructions: the
// topology and a default state). One pool per thread: systems are never shared.
class SystemPool {
 public:
  std::unique_ptr<LegSystem> take(const BipedModel& m, double mass) {
    const uint64_t key = modelHash(m);
    for (auto it = systems_.begin(); it != systems_.end(); ++it) {
      if ((*it)->model_key == key && (*it)->trunk_mass == mass) {
        std::unique_ptr<LegSystem> s = std::move(*it);
        systems_.erase(it);
        return s;
      }
    }
    ++built_;
    return std::make_unique<LegSystem>(m, mass);
  }
  void give(std::unique_ptr<LegSystem> s) {
    systems_.push_front(std::move(s));
    if (systems_.size() > kSystemPool) systems_.pop_back();
  }
  long built() const { return built_; }

 private:
  std::list<std::unique_ptr<LegSystem>> systems_;  // most recently given first
  long built_ = 0;
};

SystemPool& systemPool() {
  thread_local SystemPool pool;
  return pool;
}

struct SimbodyPlant::Impl {
  BipedModel model;
  PlantOptions options;
  bool own = true;  // vern7: our stepping over Simbody's accelerations
  double tolerance = 1e-5;
  Torque2 tau = Torque2::Zero();
  std::unique_ptr<LegSystem> leg;            // the current system
  std::unique_ptr<SimTK::Integrator> integ;  // Simbody's integrators
  int substeps = 1;                          // vern7: substeps per control step
  long mass_changes = 0, systems_built = 0, evaluations = 0;

  Impl(const BipedModel& m, const PlantOptions& opt) : model(m), options(opt) {
    own = options.integrator == "vern7";
    if (!(options.accuracy > 0) || !std::isfinite(options.accuracy))
      throw InputError("simbody plant: accuracy must be a positive number, got " +
                       io::formatDouble(options.accuracy));
    tolerance = options.accuracy;
    if (own && options.fixed_step != 0)
      throw InputError("simbody plant: --fixed-step applies to Simbody's own integrators "
                       "(rkm, rkf, rk3, rk2), not to vern7");
    if (own) {
      const long before = systemPool().built();
      leg = systemPool().take(m, m.initialTrunkMass());
      systems_built += systemPool().built() - before;
      // A system from the pool carries its last user's state: start from the default.
      leg->body_force = 0.0;
      leg->state.updTime() = 0.0;
      leg->setQU(leg->state, State4::Zero());
      leg->ankle_motor.setMobilityForce(leg->state, 0.0);
      leg->knee_motor.setMobilityForce(leg->state, 0.0);
    } else {
      leg = std::make_unique<LegSystem>(m, m.initialTrunkMass());
      ++systems_built;
      makeIntegrator();
      integ->initialize(leg->state);
    }
  }

  ~Impl() {
    if (own && leg) systemPool().give(std::move(leg));
  }

  void makeIntegrator() {
    using namespace SimTK;
    const std::string& name = options.integrator;
    if (name == "rkm") integ = std::make_unique<RungeKuttaMersonIntegrator>(leg->system);
    else if (name == "rkf") integ = std::make_unique<RungeKuttaFeldbergIntegrator>(leg->system);
    else if (name == "rk3") integ = std::make_unique<RungeKutta3Integrator>(leg->system);
    else if (name == "rk2") integ = std::make_unique<RungeKutta2Integrator>(leg->system);
    else
      throw InputError("unknown Simbody integrator '" + name +
                       "' (expected vern7, rkm, rkf, rk3 or rk2)");
    if (options.fixed_step > 0) integ->setFixedStepSize(options.fixed_step);
    integ->setAccuracy(options.accuracy);
    integ->setConstraintTolerance(std::min(1e-8, options.accuracy));
    integ->setAllowInterpolation(false);
    integ->setReturnEveryInternalStep(false);
  }

  const SimTK::State& current() const { return own ? leg->state : integ->getState(); }
  SimTK::State& advanced() { return own ? leg->state : integ->updAdvancedState(); }

  // Mass cannot live in the State (simbody #685). vern7: switch to a system built for
  // `mass` (kept from before, or new) and carry t, q, u over; rates stay continuous
  // (the carried mass changes, not the joint velocities). Simbody's integrators:
  // change the default mass properties, realize the topology again, carry t, q, u and
  // the motor torques into the new state and initialize the integrator.
  void setTrunkMass(double mass) {
    if (mass == leg->trunk_mass) return;
    ++mass_changes;
    if (own) {
      const long before = systemPool().built();
      std::unique_ptr<LegSystem> next = systemPool().take(model, mass);
      systems_built += systemPool().built() - before;
      const SimTK::State& old = leg->state;
      next->state.updTime() = old.getTime();
      next->state.updQ() = old.getQ();
      next->state.updU() = old.getU();
      next->body_force = leg->body_force;
      next->state.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
      systemPool().give(std::move(leg));
      leg = std::move(next);
      return;
    }
    const SimTK::State old = integ->getState();
    leg->trunk.setDefaultMassProperties(
        linkMassProperties(mass, leg->trunk_com, leg->trunk_inertia, 0.0));
    leg->system.realizeTopology();
    SimTK::State s = leg->system.getDefaultState();
    s.setTime(old.getTime());
    s.updQ() = old.getQ();
    s.updU() = old.getU();
    leg->ankle_motor.setMobilityForce(s, tau[0]);
    leg->knee_motor.setMobilityForce(s, tau[1]);
    integ->initialize(s);
    leg->trunk_mass = mass;
    ++systems_built;
  }

  // One control step with vern7 (N = nq + nu: 4, or 6 with the knee rotor).
  template <int N>
  void stepOwn(double dt) {
    SimTK::State& s = leg->state;
    const double t0 = s.getTime();
    double y[N];
    for (int i = 0; i < N / 2; ++i) y[i] = s.getQ()[i];
    for (int i = 0; i < N / 2; ++i) y[N / 2 + i] = s.getU()[i];
    LegSystem& L = *leg;
    auto f = [&L](const double* yy, double* d) { L.derivative<N>(yy, d); };
    // 4096 substeps of 5 µs: beyond that the motion is not worth following.
    if (!verner7::integrate<N>(f, y, dt, tolerance, &substeps, 1, 4096, &evaluations)) {
      for (int i = 0; i < N / 2; ++i) s.updQ()[i] = y[i];  // back to the step's start
      for (int i = 0; i < N / 2; ++i) s.updU()[i] = y[N / 2 + i];
      throw SimulationError("simbody plant: integrator could not meet accuracy " +
                            io::formatDouble(tolerance) + " at t = " + std::to_string(t0) +
                            " s (state non-finite or too fast)");
    }
    for (int i = 0; i < N / 2; ++i) s.updQ()[i] = y[i];
    for (int i = 0; i < N / 2; ++i) s.updU()[i] = y[N / 2 + i];
    s.updTime() = t0 + dt;
    if (N == 6) {
      // The rotor coupling drifts by the integration error: put q, u back on it.
      leg->system.realize(s, SimTK::Stage::Position);
      leg->system.project(s, 1e-10);
    }
  }
};

SimbodyPlant::SimbodyPlant(const BipedModel& model, const PlantOptions& options)
    : model_(model), impl_(std::make_unique<Impl>(model, options)) {
  schedule_ = MassSchedule::fromModel(model_);
}

SimbodyPlant::~SimbodyPlant() = default;

void SimbodyPlant::reset(double t_s, const State4& x) {
  impl_->setTrunkMass(schedule_.massAt(t_s, x[0], x[1]));
  if (impl_->own) {
    // Nothing of the previous episode carries over: the substep count starts at one.
    SimTK::State& s = impl_->leg->state;
    s.updTime() = t_s;
    impl_->leg->setQU(s, x);
    impl_->substeps = 1;
    return;
  }
  // A full initialize (≈ 0.1 ms), not reinitialize(): the error-controlled integrator
  // would otherwise carry its step-size guess over from the previous episode, and an
  // episode's result would depend on which episodes the same plant ran before (and so
  // on the number of threads of an evaluation).
  SimTK::State s = impl_->integ->getState();
  s.setTime(t_s);
  impl_->leg->setQU(s, x);
  impl_->integ->initialize(s);
}

Torque2 SimbodyPlant::step(const Torque2& tau_in, double dt) {
  if (!(dt > 0) || !std::isfinite(dt))
    throw InputError("simbody plant: step dt must be a positive number of seconds, got " +
                     io::formatDouble(dt));
  const Torque2 tau = clampTorque(tau_in);
  const double t0 = time();
  const State4 x0 = state();
  impl_->setTrunkMass(schedule_.massAt(t0, x0[0], x0[1]));
  impl_->tau = tau;
  SimTK::State& s = impl_->advanced();
  impl_->leg->ankle_motor.setMobilityForce(s, tau[0]);
  impl_->leg->knee_motor.setMobilityForce(s, tau[1]);
  if (impl_->own) {
    if (impl_->leg->constrained()) impl_->stepOwn<6>(dt);
    else impl_->stepOwn<4>(dt);
  } else {
    SimTK::Integrator& integ = *impl_->integ;
    const double t_next = t0 + dt;
    while (integ.getTime() < t_next) {
      const auto status = integ.stepTo(t_next);
      if (status == SimTK::Integrator::EndOfSimulation ||
          status == SimTK::Integrator::StartOfContinuousInterval) {
        if (integ.getTime() < t_next && integ.isSimulationOver())
          throw SimulationError("simbody plant: integrator stopped at t = " +
                                std::to_string(integ.getTime()) + " s: " +
                                SimTK::Integrator::getTerminationReasonString(
                                    integ.getTerminationReason()));
      }
    }
  }
  if (!state().allFinite())
    throw SimulationError("simbody plant: state became non-finite at t = " +
                          std::to_string(time()) + " s");
  return tau;
}

void SimbodyPlant::setBodyForce(double fx_N) {
  if (fx_N == impl_->leg->body_force) return;
  impl_->leg->body_force = fx_N;
  impl_->advanced().invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

double SimbodyPlant::time() const { return impl_->current().getTime(); }
State4 SimbodyPlant::state() const { return impl_->leg->getX(impl_->current()); }
double SimbodyPlant::trunkMass() const { return impl_->leg->trunk_mass; }
long SimbodyPlant::massChanges() const { return impl_->mass_changes; }
long SimbodyPlant::systemsBuilt() const { return impl_->systems_built; }
long SimbodyPlant::evaluations() const { return impl_->evaluations; }

double SimbodyPlant::energy() const {
  const SimTK::State& s = impl_->current();
  impl_->leg->system.realize(s, SimTK::Stage::Dynamics);
  return impl_->leg->system.calcEnergy(s);
}

State4 SimbodyPlant::derivative(const State4& x, const Torque2& tau_in) const {
  const Torque2 tau = clampTorque(tau_in);
  LegSystem& L = *impl_->leg;
  SimTK::State s = L.system.getDefaultState();
  s.setTime(impl_->current().getTime());
  L.setQU(s, x);
  L.ankle_motor.setMobilityForce(s, tau[0]);
  L.knee_motor.setMobilityForce(s, tau[1]);
  L.system.realize(s, SimTK::Stage::Position);
  if (L.constrained()) L.system.project(s, 1e-12);
  L.system.realize(s, SimTK::Stage::Acceleration);
  const double a1 = L.shank.getOneUDot(s, SimTK::MobilizerUIndex(0));
  const double a2 = L.trunk.getOneUDot(s, SimTK::MobilizerUIndex(0));
  State4 d;
  d << x[2], x[3], a1, a1 + a2;
  return d;
}

}  // namespace biped
