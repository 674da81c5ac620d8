# DFKI underactuated-lab double pendulum, design C.1 (real hardware; logs and their
# identified parameters in ../shared/data/dfki-double-pendulum/), from their model_1.0
# parameters (c1_model_1.0_parameters.yml), converted to this project's schema:
#  - angles: theirs hang down (q1 from hanging, q2 relative); ours are absolute from
#    upright, theta1 = q1 + pi, theta2 = theta1 + q2 (calibration/dfki_c1_columns.yaml).
#    The equations are the same with gravity acting from upright, so the robot simply
#    balances "upside down" at theta = pi.
#  - inertia here is about the centre of mass: I_com = I_joint - m r^2.
#  - motor rotors (Ir = 6.2872e-5 kg m^2, gear ratio gr = 6): their mass matrix (in
#    q coordinates) adds gr^2 Ir + Ir to M11, -gr Ir to M12 and gr^2 Ir to M22. Ours is
#    exactly equal with ankle.armature = (gr^2 + gr + 1) Ir, knee.armature =
#    (gr^2 + gr) Ir and the trunk's joint inertia reduced by gr Ir (the -gr Ir coupling);
#    gr^2 Ir alone, the usual reflected-inertia rule, leaves 4e-4 kg m^2 (1 %) off M12.
#  - Coulomb friction: theirs cf atan(100 qdot), ours f tanh(qdot / v_f); f = cf pi/2 and
#    v_f = pi/200 rad/s give the same saturation and the same slope at 0.
#  - b1, b2 = 0.001 (model_1.0 holds friction at nominal values; it fits inertia).
gravity: 9.81                # m/s^2
control_dt: 0.002            # s (their logs run at about 500 Hz)
shank:                       # link 1 (their link 1, shoulder to elbow)
  length: 0.2                # m, l1
  mass: 0.5234602302310271   # kg, m1
  com: 0.2                   # m, r1
  inertia: 0.01094879038227203   # kg m^2, I1 - m1 r1^2 (I1 = 0.031887199591513114)
trunk:                       # link 2
  length: 0.3                # m, l2
  mass: 0.6255677234174437   # kg, m2
  com: 0.25569305436052964   # m, r2
  inertia: 0.009593662456030341  # kg m^2, I2 - gr Ir - m2 r2^2 (I2 = 0.05086984812807257)
ankle:                       # joint 1 (their joint 1)
  stiffness: 0.0
  damping: 0.001             # N m s/rad, b1
  coulomb: 0.25132741228718347        # N m, cf1 pi/2 (cf1 = 0.16)
  coulomb_velocity: 0.015707963267948967  # rad/s, pi/200
  armature: 0.0027034977040124313     # kg m^2, (gr^2 + gr + 1) Ir
  torque_limit: 10.0         # N m, tl1
knee:                        # joint 2 (their joint 2, relative angle)
  stiffness: 0.0
  damping: 0.001             # N m s/rad, b2
  coulomb: 0.18849555921538758        # N m, cf2 pi/2 (cf2 = 0.12)
  coulomb_velocity: 0.015707963267948967
  armature: 0.002640625664384235      # kg m^2, (gr^2 + gr) Ir
  torque_limit: 10.0         # N m, tl2
