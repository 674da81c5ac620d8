#pragma once
// Which model fields a fit estimates (a list of Target, `--fit ankle.stiffness,...` in the
// command line), their lower bounds, and the model with those fields replaced by a scalar type T (double or
// a Ceres Jet), so every residual is written once and differentiated automatically.
#include <optional>
#include <string>
#include <vector>

#include "biped/model/biped_model.h"
#include "biped/plant/biped_dynamics.h"

namespace biped::identify {

// The fields that can be fitted: joint terms of either joint (the actuation delay, the
// torque gain and the friction's smoothing width included), and link inertial terms.
enum class Target {
  kAnkleStiffness, kAnkleDamping, kAnkleCoulomb, kAnkleArmature, kAnkleDelay,
  kKneeStiffness, kKneeDamping, kKneeCoulomb, kKneeArmature, kKneeDelay,
  kShankMass, kShankCom, kShankInertia, kTrunkMass, kTrunkCom, kTrunkInertia,
  kAnkleTorqueGain, kKneeTorqueGain, kAnkleCoulombVelocity, kKneeCoulombVelocity,
};

// The dotted model path of a target ("ankle.damping"), and the target of a path
// (nullopt: not fittable).
const std::string& pathOf(Target t);
std::optional<Target> targetOf(const std::string& path);
// {shank,trunk}.{mass,com,inertia}: the links' inertial terms (the rest are joint terms).
bool isLinkTerm(Target t);

// A Gaussian prior on fitted parameters: the standard deviation `rel` relative to the
// model's value of `target`, or of every fitted link term ({shank,trunk}.{mass,com,
// inertia}) when `links`.
struct PriorSigma {
  bool links = false;
  Target target = Target::kAnkleStiffness;
  double rel = 0.0;
  bool names(Target t) const;  // whether this entry sets t's prior
};

struct FitParameter {
  std::string path;  // dotted model path, e.g. "ankle.damping"
  Target target;
  double lower = 0.0;  // physical lower bound
  double upper = 0.0;  // upper bound, or 0 for none
  bool hasUpper() const { return upper > lower; }
  std::string unit;    // for the table
  // Standard deviation of a Gaussian prior centred on the model's value, in the
  // parameter's units (0: none, a flat prior within the bounds).
  double prior_sigma = 0.0;
};

// The delay bounds, s: identification may report a negative delay (a log whose torque
// column lags the motion), which a plant refuses.
constexpr double kMaxDelay = 0.1;

class ParameterSet {
 public:
  // The set of `fit`, in its order (at least one, at most 12, no duplicates); InputError
  // names IdentifyOptions::fit.
  static ParameterSet of(const std::vector<Target>& fit);
  static const std::vector<std::string>& fittablePaths();

  const std::vector<FitParameter>& params() const { return params_; }
  size_t size() const { return params_.size(); }
  bool fitsTrunkMass() const;
  bool has(Target t) const;
  int indexOf(Target t) const;  // position in the set, or −1
  std::vector<double> clamp(std::vector<double> v) const;  // into the bounds
  // Sets the bounds on the parameter block `x` of a ceres::Problem.
  template <class Problem>
  void setBounds(Problem& problem, double* x) const {
    for (size_t i = 0; i < params_.size(); ++i) {
      problem.SetParameterLowerBound(x, static_cast<int>(i), params_[i].lower);
      if (params_[i].hasUpper())
        problem.SetParameterUpperBound(x, static_cast<int>(i), params_[i].upper);
    }
  }
  std::vector<double> values(const BipedModel& m) const;  // current model values
  void apply(BipedModel& m, const std::vector<double>& v) const;

  // Gaussian priors (`--prior-sigma`), each entry's σ relative to the model's value;
  // an empty list clears them. Entries for parameters not fitted are ignored; a rel
  // that is not > 0, or a model value of 0 (no relative σ), is an InputError naming
  // IdentifyOptions::prior_sigma and the entry.
  void setPriors(const std::vector<PriorSigma>& priors, const BipedModel& m);
  bool hasPriors() const;
  // The set without the parameters at `drop` (indices), priors kept.
  ParameterSet without(const std::vector<int>& drop) const;
  // Indices of the fitted delays (ankle, knee), in set order.
  std::vector<int> delayIndices() const;

 private:
  std::vector<FitParameter> params_;
};

// The equations' parameters for scalar type T: the model's values, the fitted ones
// from `p`, and the trunk mass `m2` (unless trunk.mass is fitted).
template <typename T>
struct ModelT {
  dynamics::Inertial<T> in;
  dynamics::Joint<T> ankle, knee;
  T delay[2];  // s, actuation delay of each joint: the torque acting at t is the command at t − delay
};

template <typename T>
ModelT<T> modelWith(const BipedModel& m, const ParameterSet& ps, const T* p, double m2) {
  ModelT<T> out;
  out.in = dynamics::inertialOf<T>(m, T(m2));
  out.ankle = dynamics::jointOf<T>(m.ankle);
  out.knee = dynamics::jointOf<T>(m.knee);
  out.delay[0] = T(m.ankle.delay);
  out.delay[1] = T(m.knee.delay);
  for (size_t i = 0; i < ps.size(); ++i) {
    const T& v = p[i];
    switch (ps.params()[i].target) {
      case Target::kAnkleStiffness: out.ankle.k = v; break;
      case Target::kAnkleDamping: out.ankle.c = v; break;
      case Target::kAnkleCoulomb: out.ankle.f = v; break;
      case Target::kAnkleArmature: out.in.a1 = v; break;
      case Target::kAnkleDelay: out.delay[0] = v; break;
      case Target::kKneeDelay: out.delay[1] = v; break;
      case Target::kKneeStiffness: out.knee.k = v; break;
      case Target::kKneeDamping: out.knee.c = v; break;
      case Target::kKneeCoulomb: out.knee.f = v; break;
      case Target::kKneeArmature: out.in.a2 = v; break;
      case Target::kShankMass: out.in.m1 = v; break;
      case Target::kShankCom: out.in.c1 = v; break;
      case Target::kShankInertia: out.in.I1 = v; break;
      case Target::kTrunkMass: out.in.m2 = v; break;
      case Target::kTrunkCom: out.in.c2 = v; break;
      case Target::kTrunkInertia: out.in.I2 = v; break;
      case Target::kAnkleTorqueGain: out.ankle.g = v; break;
      case Target::kKneeTorqueGain: out.knee.g = v; break;
      case Target::kAnkleCoulombVelocity: out.ankle.v = v; break;
      case Target::kKneeCoulombVelocity: out.knee.v = v; break;
    }
  }
  return out;
}

}  // namespace biped::identify
