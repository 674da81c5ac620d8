# A robot unlike the paper's, for training the recipe on a model nobody tuned it for:
# a heavier shank with rotational inertia, a longer trunk with its own inertia, real
# joint stiffness, damping, Coulomb friction and motor armature on both joints (the
# knee still passive), and other support-phase masses.
gravity: 9.81
control_dt: 0.02
shank:
  length: 0.22               # m
  mass: 1.2                  # kg
  com: 0.13                  # m from the ankle
  inertia: 0.004             # kg m^2 about the centre of mass
trunk:
  length: 0.26
  mass: 7.0
  com: 0.24
  inertia: 0.02
ankle:
  stiffness: 0.8             # N m/rad
  damping: 0.05              # N m s/rad
  coulomb: 0.02              # N m
  armature: 0.002            # kg m^2
  torque_limit: 10.0
knee:
  stiffness: 0.5
  damping: 0.03
  coulomb: 0.01
  armature: 0.001
  torque_limit: 0.0          # passive
phase:
  trunk_mass_double_support: 3.0
  trunk_mass_single_support: 7.0
  schedule: constant
