# calibrated by biped identify (method both, fit ankle.stiffness,ankle.damping,knee.damping) from calibration/paper_k2.5_seed1_outliers.csv; prior models/paper_biped.yaml
gravity: 9.81        # m/s^2
control_dt: 0.02     # s, default control period
shank:                 # link 1, ankle to knee
  length: 0.2     # m
  mass: 0.5       # kg
  com: 0.2        # m from the lower joint
  inertia: 0    # kg m^2 about the centre of mass
trunk:                 # link 2, knee to the body mass
  length: 0.2     # m
  mass: 8.5       # kg
  com: 0.2        # m from the lower joint
  inertia: 0    # kg m^2 about the centre of mass
ankle:                 # joint 1, angle theta1
  stiffness: 2.495023603169683   # N m/rad
  damping: 0.1493183054598085     # N m s/rad
  coulomb: 0     # N m
  coulomb_velocity: 0.01  # rad/s, tanh smoothing
  armature: 0    # kg m^2
  torque_limit: 10  # N m, 0 = unactuated
knee:                 # joint 2, relative angle theta2 - theta1
  stiffness: 0   # N m/rad
  damping: 0.02993462187989965     # N m s/rad
  coulomb: 0     # N m
  coulomb_velocity: 0.01  # rad/s, tanh smoothing
  armature: 0    # kg m^2
  torque_limit: 0  # N m, 0 = unactuated
phase:
  trunk_mass_double_support: 4  # kg
  trunk_mass_single_support: 8.5  # kg
  schedule: constant   # constant | time | state
  profile: smoothstep   # linear | smoothstep | minimum_jerk
  start: double
  step_length: 0.3   # m, state schedule
