#pragma once
// Closed-form Lagrange equations of the two-link stance leg in absolute angles
// (θ1, θ2), templated on the scalar so Ceres can differentiate them. This is the
// independent second implementation beside the Simbody plant.
//
//   M(θ) θ̈ + h(θ, ω) = Q,  Q1 = τ_ankle − τ_knee,  Q2 = τ_knee
//   M11 = m1 c1² + I1 + m2 l1² + a1 + a2,  M12 = m2 l1 c2 cos(θ1 − θ2) − a2,
//   M22 = m2 c2² + I2 + a2
//   h1 = m2 l1 c2 sin(θ1 − θ2) ω2² − (m1 c1 + m2 l1) g sin θ1
//   h2 = −m2 l1 c2 sin(θ1 − θ2) ω1² − m2 c2 g sin θ2
// with the joint torques τ_ankle = g1 τ1 − k1 θ1 − c1 ω1 − f1 tanh(ω1/v1) and
// τ_knee = g2 τ2 − k2 φ − c2 φ̇ − f2 tanh(φ̇/v2) on the knee angle φ = θ2 − θ1 (g: the
// torque gains).
// The paper's eq. (14) writes −k1 θ̇1 − c1 θ̈1, which is dimensionally wrong; a spring
// on the angle and a damper on the rate is what a joint does.
#include <cmath>

#include "biped/model/biped_model.h"

namespace biped::dynamics {

template <typename T>
struct Inertial {
  T m1, c1, I1, l1, m2, c2, I2, g, a1, a2;
};

template <typename T>
struct Joint {
  T k, c, f, v;
  T g = T(1);  // torque gain
};

template <typename T>
Inertial<T> inertialOf(const BipedModel& m, const T& trunk_mass) {
  return {T(m.shank.mass), T(m.shank.com), T(m.shank.inertia), T(m.shank.length),
          trunk_mass,      T(m.trunk.com), T(m.trunk.inertia), T(m.gravity),
          T(m.ankle.armature), T(m.knee.armature)};
}

template <typename T>
Joint<T> jointOf(const JointParams& j) {
  return {T(j.stiffness), T(j.damping), T(j.coulomb), T(j.coulomb_velocity), T(j.torque_gain)};
}

// Passive torque of one joint at relative angle q and rate qd.
template <typename T>
T passiveTorque(const Joint<T>& j, const T& q, const T& qd) {
  using std::tanh;
  return -j.k * q - j.c * qd - j.f * tanh(qd / j.v);
}

template <typename T>
void massMatrix(const Inertial<T>& p, const T& th1, const T& th2, T M[2][2]) {
  using std::cos;
  M[0][0] = p.m1 * p.c1 * p.c1 + p.I1 + p.m2 * p.l1 * p.l1 + p.a1 + p.a2;
  M[0][1] = p.m2 * p.l1 * p.c2 * cos(th1 - th2) - p.a2;
  M[1][0] = M[0][1];
  M[1][1] = p.m2 * p.c2 * p.c2 + p.I2 + p.a2;
}

// Coriolis, centrifugal and gravity terms h (left-hand side).
template <typename T>
void biasForces(const Inertial<T>& p, const T& th1, const T& th2, const T& w1, const T& w2,
                T h[2]) {
  using std::sin;
  const T s12 = sin(th1 - th2);
  h[0] = p.m2 * p.l1 * p.c2 * s12 * w2 * w2 - (p.m1 * p.c1 + p.m2 * p.l1) * p.g * sin(th1);
  h[1] = -p.m2 * p.l1 * p.c2 * s12 * w1 * w1 - p.m2 * p.c2 * p.g * sin(th2);
}

// Generalized forces on (θ1, θ2) from the motor torques and the passive joint terms.
template <typename T>
void generalizedForces(const Joint<T>& ankle, const Joint<T>& knee, const T& th1, const T& th2,
                       const T& w1, const T& w2, const T& tau1, const T& tau2, T Q[2]) {
  const T t_ankle = ankle.g * tau1 + passiveTorque(ankle, th1, w1);
  const T t_knee = knee.g * tau2 + passiveTorque(knee, th2 - th1, w2 - w1);
  Q[0] = t_ankle - t_knee;
  Q[1] = t_knee;
}

// Forward dynamics: θ̈ from state and motor torques.
template <typename T>
void accelerations(const Inertial<T>& p, const Joint<T>& ankle, const Joint<T>& knee,
                   const T& th1, const T& th2, const T& w1, const T& w2, const T& tau1,
                   const T& tau2, T acc[2]) {
  T M[2][2], h[2], Q[2];
  massMatrix(p, th1, th2, M);
  biasForces(p, th1, th2, w1, w2, h);
  generalizedForces(ankle, knee, th1, th2, w1, w2, tau1, tau2, Q);
  const T r0 = Q[0] - h[0], r1 = Q[1] - h[1];
  const T det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
  acc[0] = (M[1][1] * r0 - M[0][1] * r1) / det;
  acc[1] = (M[0][0] * r1 - M[1][0] * r0) / det;
}

// Inverse dynamics: the motor torques (τ1 at the ankle, τ2 at the knee) that produce
// accelerations (α1, α2) at the given state.
template <typename T>
void motorTorques(const Inertial<T>& p, const Joint<T>& ankle, const Joint<T>& knee,
                  const T& th1, const T& th2, const T& w1, const T& w2, const T& a1,
                  const T& a2, T tau[2]) {
  T M[2][2], h[2];
  massMatrix(p, th1, th2, M);
  biasForces(p, th1, th2, w1, w2, h);
  const T Q0 = M[0][0] * a1 + M[0][1] * a2 + h[0];
  const T Q1 = M[1][0] * a1 + M[1][1] * a2 + h[1];
  // Q1 = τ_knee, Q0 + Q1 = τ_ankle (total joint torques, passive terms included).
  tau[1] = (Q1 - passiveTorque(knee, th2 - th1, w2 - w1)) / knee.g;
  tau[0] = (Q0 + Q1 - passiveTorque(ankle, th1, w1)) / ankle.g;
}

// Kinetic + gravitational + spring potential energy, J (zero height at the ankle).
template <typename T>
T totalEnergy(const Inertial<T>& p, const Joint<T>& ankle, const Joint<T>& knee, const T& th1,
              const T& th2, const T& w1, const T& w2) {
  using std::cos;
  T M[2][2];
  massMatrix(p, th1, th2, M);
  const T kinetic = T(0.5) * (M[0][0] * w1 * w1 + T(2) * M[0][1] * w1 * w2 + M[1][1] * w2 * w2);
  const T gravity = (p.m1 * p.c1 + p.m2 * p.l1) * p.g * cos(th1) + p.m2 * p.c2 * p.g * cos(th2);
  const T phi = th2 - th1;
  const T springs = T(0.5) * ankle.k * th1 * th1 + T(0.5) * knee.k * phi * phi;
  return kinetic + gravity + springs;
}

}  // namespace biped::dynamics
