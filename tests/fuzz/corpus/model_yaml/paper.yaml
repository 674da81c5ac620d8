# The double inverted pendulum of the paper (shared/paper, §II–III), exactly:
# point masses at the link ends, l1 = l2 = 0.2 m, m1 = 0.5 kg at the knee, trunk
# 4 kg in double support and 8.5 kg in single support, ankle k = 0.01 N m/rad and
# c = 0.001 N m s/rad, ankle torque ±10 N m, passive knee, control period 0.02 s.
# The paper's eq. (14) puts k on the rate and c on the acceleration; here the spring
# acts on the angle and the damper on the rate (docs/formats.md).
gravity: 9.81                # m/s^2
control_dt: 0.02             # s
shank:                       # link 1, ankle (foot fixed at O) to knee
  length: 0.2                # m
  mass: 0.5                  # kg, the knee mass m1
  com: 0.2                   # m from the ankle: the mass sits at the knee
  inertia: 0.0               # kg m^2 about the centre of mass (point mass)
trunk:                       # link 2, knee to the body mass
  length: 0.2                # m
  mass: 8.5                  # kg, single support; the phase schedule overrides it
  com: 0.2                   # m from the knee
  inertia: 0.0               # kg m^2
ankle:                       # joint 1
  stiffness: 0.01            # N m/rad
  damping: 0.001             # N m s/rad
  coulomb: 0.0               # N m
  armature: 0.0              # kg m^2
  torque_limit: 10.0         # N m
knee:                        # joint 2, relative angle theta2 - theta1
  stiffness: 0.0
  damping: 0.0
  coulomb: 0.0
  armature: 0.0
  torque_limit: 0.0          # passive, as in the paper
phase:
  trunk_mass_double_support: 4.0   # kg
  trunk_mass_single_support: 8.5   # kg
  schedule: constant               # constant (trunk.mass) | time | state
