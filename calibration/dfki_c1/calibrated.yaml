# calibrated by biped identify (method equation, fit ankle.damping,ankle.coulomb,knee.damping,knee.coulomb) from ../shared/data/dfki-double-pendulum/c1_sysid_20230629-143339.csv ../shared/data/dfki-double-pendulum/c1_sysid_20230629-143524.csv; prior models/dfki_c1.yaml
gravity: 9.81        # m/s^2
control_dt: 0.002     # s, default control period
shank:                 # link 1, ankle to knee
  length: 0.2     # m
  mass: 0.5234602302310271       # kg
  com: 0.2        # m from the lower joint
  inertia: 0.01094879038227203    # kg m^2 about the centre of mass
trunk:                 # link 2, knee to the body mass
  length: 0.3     # m
  mass: 0.6255677234174437       # kg
  com: 0.25569305436052964        # m from the lower joint
  inertia: 0.009593662456030341    # kg m^2 about the centre of mass
ankle:                 # joint 1, angle theta1
  stiffness: 0   # N m/rad
  damping: 0.004666739004415193     # N m s/rad
  coulomb: 0.20253089656001558     # N m
  coulomb_velocity: 0.015707963267948967  # rad/s, tanh smoothing
  armature: 0.0027034977040124313    # kg m^2
  torque_limit: 10  # N m, 0 = unactuated
knee:                 # joint 2, relative angle theta2 - theta1
  stiffness: 0   # N m/rad
  damping: 0.007612758370441776     # N m s/rad
  coulomb: 0.14846850517415824     # N m
  coulomb_velocity: 0.015707963267948967  # rad/s, tanh smoothing
  armature: 0.002640625664384235    # kg m^2
  torque_limit: 10  # N m, 0 = unactuated
phase:
  trunk_mass_double_support: 0.6255677234174437  # kg
  trunk_mass_single_support: 0.6255677234174437  # kg
  schedule: constant   # constant | time | state
  profile: smoothstep   # linear | smoothstep | minimum_jerk
  start: double
  step_length: 0.3   # m, state schedule
