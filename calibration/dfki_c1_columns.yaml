# Column map of the DFKI double-pendulum logs (../shared/data/dfki-double-pendulum/
# c1_sysid_*.csv) onto the project's conventions (docs/formats.md), for models/dfki_c1.yaml.
# Their q1 is link 1's angle from hanging; ours is from upright, same sense of rotation
# (theta1 = q1 + pi: the fit residual with sign -1 is worse, docs/identify.md).
# Their q2 is relative to link 1 (theta2 = theta1 + q2). Both joints are driven;
# tau_meas is the motor's measured torque, an instantaneous sample (not held).
torque_timing: sample
time: {column: time, units: s}
theta1: {column: pos_meas1, units: rad, offset: pi}
theta2: {column: pos_meas2, units: rad, relative: true}
omega1: {column: vel_meas1, units: rad/s}
omega2: {column: vel_meas2, units: rad/s, relative: true}
tau1: {column: tau_meas1, units: N m}
tau2: {column: tau_meas2, units: N m}
