"""biped: the stance-leg model of a biped, its plants, identification, training and benchmarks.

The library's own code runs every job (this package is bindings, not a second
implementation); results come back as the dicts of the JSON files the command-line
program writes. Errors are biped.InputError (a ValueError) and biped.SimulationError
(a RuntimeError), each carrying the library's one-line message. Long calls release
the GIL and stop at the next episode or run on Ctrl-C (KeyboardInterrupt).

A policy= argument is the path of a policy.qtable, "lqr", "none", a biped.Policy, or
any Python callable obs -> torque (or an object with act(obs) and optionally reset()),
where obs = (theta1, theta2, omega1, omega2, trunk_mass) as the controller measures it.
"""
from ._biped import (  # noqa: F401
    EnvCore,
    IdentifyResult,
    InputError,
    Model,
    Plant,
    Policy,
    Rng,
    SimulationError,
    TrainedPolicy,
    data_file,
    evaluate,
    identify,
    load_policy,
    lqr,
    record,
    robustness,
    scenario,
    simulate,
    train,
)

from ._biped import robustness_categories as _robustness_categories

# The robustness benchmark's categories, in the order of its tables.
ROBUSTNESS_CATEGORIES = tuple(_robustness_categories())

__all__ = [
    "EnvCore",
    "IdentifyResult",
    "InputError",
    "Model",
    "Plant",
    "Policy",
    "Rng",
    "SimulationError",
    "TrainedPolicy",
    "data_file",
    "evaluate",
    "identify",
    "load_policy",
    "lqr",
    "record",
    "robustness",
    "scenario",
    "simulate",
    "train",
    "ROBUSTNESS_CATEGORIES",
]
