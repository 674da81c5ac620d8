// Debian's libsimbody is built without NDEBUG and StateImpl.h changes class layout
// with it: code compiled with NDEBUG against it crashes in realizeTopology.
#ifdef NDEBUG
#error "simbody_plant.cc must not be compiled with NDEBUG (Debian's Simbody 3.7 is built without it and its headers change layout with it)"
#endif

// The reference plant. One Simbody derivative evaluation costs about the same whatever
// the forces (~36 000 instructions on vern7's path below; BENCHMARKS.md), so the cost of
// a control step is the number of evaluations. Two ways to integrate:
// - "vern7" (default), "dp5": an error-controlled Runge-Kutta pair over Simbody's
//   accelerations, in equal substeps per control step (vern7 near upright: one, 10
//   evaluations); a trunk-mass change switches to a Simbody system built for that mass,
//   kept for reuse (Simbody keeps mass in the topology, not in the State), instead of
//   rebuilding one; with knee armature, over the two coordinates the rotor's coupling
//   leaves.
// - "rkm", "rkf", "rk3", "rk2": Simbody's own integrators (RKM at accuracy 1e-5 takes
//   ~18 evaluations per control step under a policy's switching torque; each mass
//   change rebuilds the topology and re-initializes).
#include "biped/plant/simbody_plant.h"

#include <Simbody.h>

#include <cmath>
#include <cstdio>
#include <list>
#include <stdexcept>
#include <string>

#include "biped/io/csv.h"
#include "biped/core/error.h"
#include "plant/dormand_prince.h"
#include "plant/verner7.h"

namespace biped {

namespace {

// Every force on the leg, in one place: gravity on each link's centre of mass, the
// joints' springs, dampers and smoothed Coulomb friction, the motor torques and the
// horizontal push on the body. The values that change between control steps (motor
// torques, push) live in `Drive`, which the plant owns per system; after changing one
// it invalidates the Dynamics stage. Both ways of evaluating the dynamics use it: as a
// Simbody force element (realize through Dynamics, Simbody's own integrators,
// energy) and called directly by the fast derivative (derivativeFast below).
struct Drive {
  double tau1 = 0.0, tau2 = 0.0;  // N m, ankle and knee motor torques
  double body_force = 0.0;        // N, horizontal, at the trunk's centre of mass
};

class LegForces : public SimTK::Force::Custom::Implementation {
 public:
  LegForces(const SimTK::MobilizedBody& shank, const SimTK::MobilizedBody& trunk,
            const BipedModel& m, const Drive* drive)
      : shank_(shank), trunk_(trunk), ankle_(m.ankle), knee_(m.knee), g_(m.gravity), drive_(drive) {}

  // What add() reads of the system that does not change between evaluations (the
  // indices of the two joints' q and u, the bodies' masses and mass centres): read from
  // Simbody once per system (Instance stage) and again when its masses change, instead
  // of through a dozen API calls per evaluation (a fifth of the force's cost).
  void cacheLayout(const SimTK::State& s) {
    q1_ = shank_.getFirstQIndex(s);
    q2_ = trunk_.getFirstQIndex(s);
    u1_ = shank_.getFirstUIndex(s);
    u2_ = trunk_.getFirstUIndex(s);
    b1_ = shank_.getMobilizedBodyIndex();
    b2_ = trunk_.getMobilizedBodyIndex();
    m1_ = shank_.getBodyMass(s);
    m2_ = trunk_.getBodyMass(s);
    com1_ = shank_.getBodyMassCenterStation(s);
    com2_ = trunk_.getBodyMassCenterStation(s);
  }

  // Adds the leg's forces to the two vectors (Velocity stage for the dampers and the
  // bodies' rotations). Gravity acts at each body's mass centre with its mass as
  // Simbody holds them (cacheLayout), so a trunk-mass change reaches it with the mass
  // properties. The arithmetic of MobilizedBody::applyOneMobilityForce and
  // applyForceToBodyPoint, on the cached indices.
  void add(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
           SimTK::Vector& mobilityForces) const {
    const SimTK::Vector& q = s.getQ();
    const SimTK::Vector& u = s.getU();
    const double q1 = q[q1_], u1 = u[u1_];
    const double q2 = q[q2_], u2 = u[u2_];
    mobilityForces[u1_] += ankle_.torque_gain * drive_->tau1 + passive(ankle_, q1, u1);
    mobilityForces[u2_] += knee_.torque_gain * drive_->tau2 + passive(knee_, q2, u2);
    const SimTK::Vec3 f1(0, -m1_ * g_, 0);
    bodyForces[b1_] += SimTK::SpatialVec((shank_.getBodyRotation(s) * com1_) % f1, f1);
    const SimTK::Vec3 f2(drive_->body_force, -m2_ * g_, 0);
    bodyForces[b2_] += SimTK::SpatialVec((trunk_.getBodyRotation(s) * com2_) % f2, f2);
  }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector& mobilityForces) const override {
    add(s, bodyForces, mobilityForces);
  }
  // Gravity (height of each centre of mass above the ankle) and the springs.
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    const double q1 = shank_.getOneQ(s, SimTK::MobilizerQIndex(0));
    const double q2 = trunk_.getOneQ(s, SimTK::MobilizerQIndex(0));
    const double y1 = shank_.findMassCenterLocationInGround(s)[1];
    const double y2 = trunk_.findMassCenterLocationInGround(s)[1];
    return g_ * (shank_.getBodyMass(s) * y1 + trunk_.getBodyMass(s) * y2) +
           0.5 * ankle_.stiffness * q1 * q1 + 0.5 * knee_.stiffness * q2 * q2;
  }

 private:
  static double passive(const JointParams& j, double q, double u) {
    return -j.stiffness * q - j.damping * u - j.coulomb * std::tanh(u / j.coulomb_velocity);
  }
  SimTK::MobilizedBody shank_, trunk_;
  JointParams ankle_, knee_;
  double g_;
  const Drive* drive_;
  SimTK::QIndex q1_, q2_;
  SimTK::UIndex u1_, u2_;
  SimTK::MobilizedBodyIndex b1_, b2_;
  double m1_ = 0.0, m2_ = 0.0;  // kg
  SimTK::Vec3 com1_, com2_;     // m, mass centres in the bodies' frames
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
  double trunk_mass = 0.0;
  double trunk_com = 0.0, trunk_inertia = 0.0;
  uint64_t model_key = 0;  // modelHash() of the model it was built from
  Drive drive;             // motor torques and push, read by `leg_forces`
  LegForces* leg_forces = nullptr;  // owned by `forces`
  SimTK::State state;      // vern7: the plant's state lives here
  // Scratch of the derivative evaluation (no allocation per evaluation).
  SimTK::Vector f_mob, no_udot, residual;
  // The columns of J, which maps (u1, u2) to the tree's u: (1, 0) and (0, 1), or with
  // the knee rotor (1, 0, 0) and (0, 1, 1); and M times them.
  SimTK::Vector unit0, unit1, m_col0, m_col1;
  SimTK::Vector_<SimTK::SpatialVec> f_body;
  int rotor_q = -1, rotor_u = -1;  // the rotor's q and u in the state (-1: no rotor)

  LegSystem(const BipedModel& m, uint64_t key, double mass) : trunk_mass(mass), model_key(key) {
    using namespace SimTK;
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
    auto* lf = new LegForces(shank, trunk, m, &drive);
    leg_forces = lf;
    Force::Custom(forces, lf);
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
    leg_forces->cacheLayout(state);
    const int nu = state.getNU();
    f_mob.resize(nu);
    no_udot.resize(nu);
    no_udot = 0;
    // derivative() and setTreeQU() index q and u directly: shank first, then the knee.
    if (shank.getFirstQIndex(state) != 0 || trunk.getFirstQIndex(state) != 1 ||
        shank.getFirstUIndex(state) != 0 || trunk.getFirstUIndex(state) != 1)
      throw std::logic_error("simbody plant: unexpected q/u layout");
    unit0.resize(nu);
    unit1.resize(nu);
    m_col0.resize(nu);
    m_col1.resize(nu);
    unit0 = 0;
    unit1 = 0;
    unit0[shank.getFirstUIndex(state)] = 1;
    unit1[trunk.getFirstUIndex(state)] = 1;
    if (constrained()) {
      rotor_q = knee_rotor.getFirstQIndex(state);
      rotor_u = knee_rotor.getFirstUIndex(state);
      unit1[rotor_u] = 1;  // the rotor turns with the knee
    }
    f_body.resize(matter.getNumBodies());
  }

  // The motor torques and push changed: forces computed before no longer hold.
  void setDrive(SimTK::State& s, double tau1, double tau2) {
    if (tau1 == drive.tau1 && tau2 == drive.tau2) return;
    drive.tau1 = tau1;
    drive.tau2 = tau2;
    s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
  }

  bool constrained() const { return knee_rotor.isInSubsystem(); }

  // The tree's q and u from y = (θ1, knee angle, their rates), the rotor on the knee.
  void setTreeQU(SimTK::State& s, const double* y) const {
    SimTK::Vector& q = s.updQ();
    q[0] = y[0];
    q[1] = y[1];
    if (rotor_q >= 0) q[rotor_q] = y[1];
    SimTK::Vector& u = s.updU();
    u[0] = y[2];
    u[1] = y[3];
    if (rotor_u >= 0) u[rotor_u] = y[3];
  }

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

  // dy/dt at y = (θ1, knee angle, their rates) with the drive (motor torques, push) as
  // set. The matter subsystem realizes only the position and velocity kinematics
  // (realize(Velocity) also walks every subsystem's stages, 28 000 of an evaluation's
  // 51 000 instructions; the kinematics are all the inverse dynamics reads), q̇ = u (pin
  // joints), the leg's forces are added directly, and u̇ = M⁻¹ (f − c(q, u)) from
  // Simbody's inverse dynamics (the Coriolis and gyroscopic terms c) and Simbody's M (two
  // multiplyByM passes), solved as 2 × 2: the same multibody equations as
  // realize(Acceleration), cheaper than the O(n) M⁻¹ operator, whose articulated-body
  // inertias cost more than the two passes at n = 2. The knee rotor's coupling (rotor
  // angle = knee angle) is linear with a constant J, so the reduced equations are
  // Jᵀ M J u̇ = Jᵀ (f − c) exactly (no J̇ term, and the coupling's force drops out of
  // them): the rotor's u is the knee's and its row adds to the knee's. Time is not
  // touched: no force of the leg depends on it, and leaving it keeps the Time stage valid.
  void derivative(const double* y, double* dydt) {
    setTreeQU(state, y);
    matter.realizePositionKinematics(state);
    matter.realizeVelocityKinematics(state);
    f_mob = 0;
    f_body = SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0));
    leg_forces->add(state, f_body, f_mob);
    // residual = c − f; u̇ = (Jᵀ M J)⁻¹ Jᵀ (f − c) with M from Simbody (two O(n) passes,
    // on J's columns) and the 2 × 2 solve by hand: cheaper than the articulated-body
    // inertias that multiplyByMInv needs for every new q.
    matter.calcResidualForceIgnoringConstraints(state, f_mob, f_body, no_udot, residual);
    matter.multiplyByM(state, unit0, m_col0);  // M J's columns, into kept vectors (calcM
    matter.multiplyByM(state, unit1, m_col1);  // allocates its own each call)
    double m00 = m_col0[0], m01 = m_col1[0], m11 = m_col1[1];
    double r0 = residual[0], r1 = residual[1];
    if (rotor_u >= 0) {
      m11 += m_col1[rotor_u];
      r1 += residual[rotor_u];
    }
    const double inv_det = 1.0 / (m00 * m11 - m01 * m01);
    dydt[2] = (m01 * r1 - m11 * r0) * inv_det;
    dydt[3] = (m01 * r0 - m00 * r1) * inv_det;
    dydt[0] = y[2];
    dydt[1] = y[3];
  }
};

// Finished plants and mass changes hand their systems here; a plant needing a system
// for (model, mass) takes one back instead of building it (~1e6 instructions: the
// topology and a default state). One pool per thread: systems are never shared.
class SystemPool {
 public:
  // `key` is modelHash(m), computed once per plant by the caller (hashing the model's
  // YAML costs more than a warm mass change itself).
  std::unique_ptr<LegSystem> take(const BipedModel& m, uint64_t key, double mass) {
    for (auto it = systems_.begin(); it != systems_.end(); ++it) {
      if ((*it)->model_key == key && (*it)->trunk_mass == mass) {
        std::unique_ptr<LegSystem> s = std::move(*it);
        systems_.erase(it);
        return s;
      }
    }
    ++built_;
    return std::make_unique<LegSystem>(m, key, mass);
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
  uint64_t model_key = 0;  // modelHash(model), the pool's key
  PlantOptions options;
  bool own = true;  // vern7 or dp5: our stepping over Simbody's accelerations
  bool dp5 = false;  // Dormand–Prince 5(4) instead of Verner 7(6)
  double tolerance = 1e-5;
  std::unique_ptr<LegSystem> leg;            // the current system
  std::unique_ptr<SimTK::Integrator> integ;  // Simbody's integrators
  int substeps = 1;                          // vern7 / dp5: substeps per control step
  long mass_changes = 0, systems_built = 0, evaluations = 0;

  Impl(const BipedModel& m, const PlantOptions& opt) : model(m), model_key(modelHash(m)), options(opt) {
    own = options.integrator == "vern7" || options.integrator == "dp5";
    dp5 = options.integrator == "dp5";
    if (!(options.accuracy > 0) || !std::isfinite(options.accuracy))
      throw InputError("simbody plant: accuracy must be a positive number, got " +
                       io::formatDouble(options.accuracy));
    tolerance = options.accuracy;
    if (own && options.fixed_step != 0)
      throw InputError("simbody plant: fixed_step applies to Simbody's own integrators "
                       "(rkm, rkf, rk3, rk2), not to " + options.integrator);
    if (own) {
      const long before = systemPool().built();
      leg = systemPool().take(m, model_key, m.initialTrunkMass());
      systems_built += systemPool().built() - before;
      // A system from the pool carries its last user's state: start from the default.
      leg->drive = Drive();
      leg->state.updTime() = 0.0;
      leg->setQU(leg->state, State4::Zero());
    } else {
      leg = std::make_unique<LegSystem>(m, model_key, m.initialTrunkMass());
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
                       "' (expected vern7, dp5, rkm, rkf, rk3 or rk2)");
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
      std::unique_ptr<LegSystem> next = systemPool().take(model, model_key, mass);
      systems_built += systemPool().built() - before;
      const SimTK::State& old = leg->state;
      next->state.updTime() = old.getTime();
      next->state.updQ() = old.getQ();
      next->state.updU() = old.getU();
      next->drive = leg->drive;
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
    integ->initialize(s);
    leg->leg_forces->cacheLayout(integ->getState());
    leg->trunk_mass = mass;
    ++systems_built;
  }

  // One control step with vern7 or dp5 over y = (θ1, knee angle, their rates); the knee
  // rotor, if any, follows the knee exactly (LegSystem::derivative).
  void stepOwn(double dt) {
    SimTK::State& s = leg->state;
    const double t0 = s.getTime();
    double y[4] = {s.getQ()[0], s.getQ()[1], s.getU()[0], s.getU()[1]};
    LegSystem& L = *leg;
    auto f = [&L](const double* yy, double* d) { L.derivative(yy, d); };
    // 4096 substeps of 5 µs: beyond that the motion is not worth following.
    const bool ok = dp5 ? dormand_prince::integrate<4>(f, y, dt, tolerance, &substeps, 1, 4096,
                                                       &evaluations)
                        : verner7::integrate<4>(f, y, dt, tolerance, &substeps, 1, 4096,
                                                &evaluations);
    L.setTreeQU(s, y);  // on failure y is the step's start
    if (!ok) {
      throw SimulationError("simbody plant: integrator could not meet accuracy " +
                            io::formatDouble(tolerance) + " at t = " + std::to_string(t0) +
                            " s (state non-finite or too fast)");
    }
    s.updTime() = t0 + dt;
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
  impl_->leg->setDrive(impl_->advanced(), tau[0], tau[1]);
  if (impl_->own) {
    impl_->stepOwn(dt);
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
  if (fx_N == impl_->leg->drive.body_force) return;
  impl_->leg->drive.body_force = fx_N;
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
  // A fresh state (a copy of the current one can carry stale cache entries) and the
  // drive at `tau`, restored afterwards; realize(Acceleration), Simbody's own path.
  SimTK::State s = L.system.getDefaultState();
  s.setTime(impl_->current().getTime());
  L.setQU(s, x);
  const Drive saved = L.drive;
  L.drive.tau1 = tau[0];
  L.drive.tau2 = tau[1];
  L.system.realize(s, SimTK::Stage::Position);
  if (L.constrained()) L.system.project(s, 1e-12);
  L.system.realize(s, SimTK::Stage::Acceleration);
  L.drive = saved;
  const double a1 = L.shank.getOneUDot(s, SimTK::MobilizerUIndex(0));
  const double a2 = L.trunk.getOneUDot(s, SimTK::MobilizerUIndex(0));
  State4 d;
  d << x[2], x[3], a1, a1 + a2;
  return d;
}

}  // namespace biped
