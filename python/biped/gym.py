"""biped.gym.BalanceEnv: the calibrated stance leg as a Gymnasium environment.

reset(seed=...) -> (obs, info); step(action) -> (obs, reward, terminated, truncated, info).
The observation is what the controller measures, (theta1, theta2, omega1, omega2,
trunk_mass), through the scenario's sensor noise; the action the ankle torque
(continuous within the model's torque limit, or an index into the training config's
torque levels with action="discrete"). Reward, failure bounds and episode length come
from the training config (a scenario file, when given, sets the episode length by its
duration). Each episode's plant is drawn from the config's randomize: section, the
identification's values and covariance with uncertainty="identify.json", and the
scenario's mismatch, phase schedule, pushes, delay, lag and torque noise.

Where gymnasium is importable the environment subclasses gymnasium.Env and uses its
spaces; otherwise it keeps the same contract with the minimal Box and Discrete below.
Every random draw (episodes, action_space.sample()) comes from the library's Rng,
seeded by reset(seed=...).
"""
import math

import numpy as np

from . import _biped

try:  # optional: Debian does not package gymnasium
    import gymnasium as _gymnasium
except ImportError:  # pragma: no cover - depends on the machine
    _gymnasium = None

# The stream purpose of action_space.sample() (apart from the environment's own).
_SAMPLE_PURPOSE = 106


class Box:
    """A box in R^n (Gymnasium's Box contract: shape, dtype, low, high, sample, contains, seed)."""

    def __init__(self, low, high, shape=None, dtype=np.float64):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.shape(low)
        self.shape = tuple(shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.any(self.low > self.high):
            raise ValueError("Box: low > high")
        self._rng = _biped.Rng(0)

    def seed(self, seed=None):
        self._rng = _biped.Rng.stream(0 if seed is None else int(seed), _SAMPLE_PURPOSE, 0)
        return [seed]

    def sample(self):
        out = np.empty(self.shape, dtype=self.dtype)
        flat = out.reshape(-1)
        lo, hi = self.low.reshape(-1), self.high.reshape(-1)
        for i in range(flat.size):
            a, b = float(lo[i]), float(hi[i])
            if math.isfinite(a) and math.isfinite(b):
                flat[i] = self._rng.uniform(a, b)
            elif math.isfinite(a):
                flat[i] = a - math.log(1.0 - self._rng.uniform())
            elif math.isfinite(b):
                flat[i] = b + math.log(1.0 - self._rng.uniform())
            else:
                flat[i] = self._rng.normal()
        return out

    def contains(self, x):
        try:
            x = np.asarray(x, dtype=self.dtype)
        except (TypeError, ValueError):
            return False
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __contains__(self, x):
        return self.contains(x)

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


class Discrete:
    """{0, ..., n-1} (Gymnasium's Discrete contract)."""

    def __init__(self, n):
        self.n = int(n)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self.start = 0
        self._rng = _biped.Rng(0)

    def seed(self, seed=None):
        self._rng = _biped.Rng.stream(0 if seed is None else int(seed), _SAMPLE_PURPOSE, 0)
        return [seed]

    def sample(self):
        return np.int64(self._rng.below(self.n))

    def contains(self, x):
        if isinstance(x, (int, np.integer)):
            v = int(x)
        elif isinstance(x, np.ndarray) and x.shape == () and np.issubdtype(x.dtype, np.integer):
            v = int(x)
        else:
            return False
        return 0 <= v < self.n

    def __contains__(self, x):
        return self.contains(x)

    def __repr__(self):
        return f"Discrete({self.n})"


_Base = _gymnasium.Env if _gymnasium is not None else object


def _path(p):
    return None if p is None else str(p)


class BalanceEnv(_Base):
    """Balance the stance leg; see the module's documentation.

    model: a biped.Model or a model file. config: a training config YAML (default: the
    built-in default); set: its PATH=VALUE overrides. uncertainty: identify.json of the
    robot (plants drawn per episode from its values and covariance, scaled by
    uncertainty_scale). scenario: a scenario file (phase schedule, pushes, noise, delay,
    lag, mismatch; scenario_set: its overrides). plant: "analytic" (the twin, default)
    or "simbody". action: "continuous" or "discrete". max_steps: episode length
    (default: the config's, or the scenario's duration).
    """

    metadata = {"render_modes": []}
    render_mode = None
    spec = None
    if _gymnasium is None:
        # What gymnasium.Env provides and wrappers and checkers use.
        unwrapped = property(lambda self: self)

    def __init__(self, model="models/paper_biped.yaml", config=None, set=(), uncertainty=None,
                 uncertainty_scale=1.0, scenario=None, scenario_set=(), plant="analytic",
                 action="continuous", max_steps=0, integrator="", accuracy=0.0):
        if isinstance(model, _biped.Model):
            self.model = model
        else:
            path = str(model)
            self.model = _biped.Model.load(path if path.startswith("/") else _biped.data_file(path))
        if action not in ("continuous", "discrete"):
            raise _biped.InputError(f"BalanceEnv: action '{action}': expected continuous or discrete")
        self._core = _biped.EnvCore(self.model, _path(config), list(set), _path(uncertainty),
                                    float(uncertainty_scale), _path(scenario), list(scenario_set),
                                    plant, integrator, float(accuracy), int(max_steps))
        self.dt = self._core.dt
        self.max_steps = self._core.max_steps
        self._discrete = action == "discrete"
        spaces = _gymnasium.spaces if _gymnasium is not None else None
        inf = np.inf
        obs_low = np.array([-inf, -inf, -inf, -inf, 0.0])
        obs_high = np.full(5, inf)
        if self._discrete:
            self.levels = list(self._core.levels)
            if not self.levels:
                raise _biped.InputError("BalanceEnv: the training config has no torque levels")
            self.action_space = spaces.Discrete(len(self.levels)) if spaces else Discrete(len(self.levels))
        else:
            limit = self._core.torque_limit(0)
            if not limit > 0:
                raise _biped.InputError(f"{self.model.source}: the ankle has no motor (ankle.torque_limit is 0)")
            self.action_space = (spaces.Box(-limit, limit, (1,), np.float64) if spaces
                                 else Box(-limit, limit, (1,), np.float64))
        self.observation_space = (spaces.Box(obs_low, obs_high, (5,), np.float64) if spaces
                                  else Box(obs_low, obs_high, (5,), np.float64))
        self._seed = 0
        self._episode = None
        self.action_space.seed(0)

    def reset(self, *, seed=None, options=None):
        if _gymnasium is not None:
            super().reset(seed=seed)
        if seed is not None:
            self._seed = int(seed)
            self._episode = 0
            self.action_space.seed(self._seed)
        else:
            self._episode = 0 if self._episode is None else self._episode + 1
        x0 = None if not options else options.get("x0")
        obs = self._core.reset(self._seed, self._episode, x0)
        return obs, {"episode": self._episode, "seed": self._seed}

    def step(self, action):
        if self._discrete:
            return self._core.step_index(int(action))
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.size < 1:
            raise _biped.InputError("BalanceEnv: empty action")
        return self._core.step(float(a[0]))

    def episode_info(self):
        """What this episode's plant is: its model, noise levels, delay, lag, pushes."""
        return self._core.episode_info()

    @property
    def state(self):
        """The true state (theta1, theta2, omega1, omega2) of the plant."""
        return self._core.state

    def render(self):
        return None

    def close(self):
        pass
