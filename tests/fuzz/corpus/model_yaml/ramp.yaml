# The paper's biped going from double to single support: trunk mass 4 → 8.5 kg over
# 0.5 s starting at t = 1 s (smoothstep profile), then back to double support at 6 s.
gravity: 9.81
control_dt: 0.02
shank: {length: 0.2, mass: 0.5, com: 0.2, inertia: 0.0}
trunk: {length: 0.2, mass: 8.5, com: 0.2, inertia: 0.0}
ankle: {stiffness: 0.01, damping: 0.001, coulomb: 0.0, armature: 0.0, torque_limit: 10.0}
knee: {stiffness: 0.0, damping: 0.0, coulomb: 0.0, armature: 0.0, torque_limit: 0.0}
phase:
  trunk_mass_double_support: 4.0
  trunk_mass_single_support: 8.5
  schedule: time
  profile: smoothstep
  start: double
  transitions:
    - {start: 1.0, duration: 0.5, to: single}
    - {start: 6.0, duration: 0.5, to: double}
