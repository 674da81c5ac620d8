# A larger robot with a stronger ankle motor: other support-phase masses (6 and 14 kg),
# longer links, a 20 N m ankle torque limit, light joint damping, passive knee.
gravity: 9.81
control_dt: 0.02
shank:
  length: 0.3
  mass: 0.9
  com: 0.3
  inertia: 0.0
trunk:
  length: 0.28
  mass: 14.0
  com: 0.28
  inertia: 0.0
ankle:
  stiffness: 0.05
  damping: 0.005
  coulomb: 0.0
  armature: 0.0
  torque_limit: 20.0
knee:
  stiffness: 0.0
  damping: 0.002
  coulomb: 0.0
  armature: 0.0
  torque_limit: 0.0
phase:
  trunk_mass_double_support: 6.0
  trunk_mass_single_support: 14.0
  schedule: constant
