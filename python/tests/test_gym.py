# biped.gym.BalanceEnv keeps the Gymnasium contract (the checks gymnasium.utils.env_checker
# makes, written out here because Debian does not package gymnasium) and simulates
# what it says: the training config's reward, bounds and length, the scenario's phase
# schedule and noise, plants drawn from the identification's covariance.
import inspect
import json
import os
import subprocess
import sys

import numpy as np
import pytest

import biped
import biped.gym
from conftest import CALIBRATED, IDENTIFY_JSON, PAPER, POLICY

SCENARIO = "models/scenarios/dsp_to_ssp.yaml"


def rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out.append(np.r_[obs, r])
        if term or trunc:
            break
    return out


@pytest.mark.parametrize("action", ["continuous", "discrete"])
def test_spaces_and_signatures(action):
    env = biped.gym.BalanceEnv(model=PAPER, action=action)
    # reset(*, seed=None, options=None) and step(action), as Gymnasium's checker requires.
    params = inspect.signature(env.reset).parameters
    assert "seed" in params and "options" in params
    assert params["seed"].kind == inspect.Parameter.KEYWORD_ONLY
    osp, asp = env.observation_space, env.action_space
    assert osp.shape == (5,) and osp.dtype == np.float64
    if action == "continuous":
        assert asp.shape == (1,) and asp.dtype == np.float64
        assert asp.low[0] == -10.0 and asp.high[0] == 10.0  # the ankle's torque limit
        assert asp.contains(np.array([9.9])) and not asp.contains(np.array([10.1]))
        assert not asp.contains(np.array([0.0, 0.0]))
    else:
        assert asp.n == 27  # the default config's ankle levels
        assert asp.contains(0) and asp.contains(np.int64(26)) and not asp.contains(27) and not asp.contains(1.5)
    assert env.unwrapped is env and env.metadata["render_modes"] == [] and env.render_mode is None
    obs, info = env.reset(seed=123)
    assert isinstance(obs, np.ndarray) and obs.dtype == osp.dtype and osp.contains(obs)
    assert isinstance(info, dict)
    for _ in range(20):
        a = asp.sample()
        assert asp.contains(a)
        res = env.step(a)
        assert isinstance(res, tuple) and len(res) == 5
        obs, reward, terminated, truncated, info = res
        assert osp.contains(obs) and obs.dtype == osp.dtype
        assert isinstance(reward, float) and np.isfinite(reward)
        assert isinstance(terminated, bool) and isinstance(truncated, bool)
        assert isinstance(info, dict) and info["state"].shape == (4,)
        if terminated or truncated:
            break


def test_seeding_is_reproducible_and_seeds_differ():
    env = biped.gym.BalanceEnv(model=PAPER, scenario="models/scenarios/noisy_sensors.yaml")
    o1, _ = env.reset(seed=123)
    o2, _ = env.reset(seed=123)
    assert np.array_equal(o1, o2)
    o3, _ = env.reset(seed=124)
    assert not np.array_equal(o1, o3)
    # The same seed and actions: the same episode, noise included.
    acts = [np.array([v]) for v in np.linspace(-2, 2, 30)]
    a, b = rollout(env, 7, acts), rollout(env, 7, acts)
    assert all(np.array_equal(x, y) for x, y in zip(a, b)) and len(a) == len(b)
    # action_space.sample() is seeded by reset(seed=...).
    env.reset(seed=9)
    s1 = [env.action_space.sample() for _ in range(5)]
    env.reset(seed=9)
    assert all(np.array_equal(x, y) for x, y in zip(s1, [env.action_space.sample() for _ in range(5)]))
    # Unseeded resets go on to the next episode of the same seed: reproducible too.
    env.reset(seed=5)
    first = env.reset()[0]
    env.reset(seed=5)
    assert np.array_equal(env.reset()[0], first)
    # Two environments built alike agree.
    other = biped.gym.BalanceEnv(model=PAPER, scenario="models/scenarios/noisy_sensors.yaml")
    assert np.array_equal(other.reset(seed=123)[0], o1)


def test_noise_free_observation_is_the_state_and_the_reward_is_the_configs():
    env = biped.gym.BalanceEnv(model=PAPER, set=["randomize.push.probability=0", "trunk_mass.random=false",
                                                 "randomize.lag=[0,0]", "randomize.delay=[0,0]"])
    obs, _ = env.reset(seed=1)
    assert np.array_equal(obs[:4], env.state) and np.all(np.abs(obs[:4]) <= 0.05)
    assert obs[4] == 8.5  # the model's constant trunk mass
    prev = 0.0
    for u in [0.1, -0.05, 0.02]:
        obs, r, term, trunc, info = env.step([u])
        x = info["state"]
        assert np.array_equal(obs[:4], x)
        # default reward: angle_cost 0.01, rate_cost 1e-4, torque_cost 1e-3
        expected = -0.01 * (x[0] ** 2 + x[1] ** 2) - 1e-4 * (x[2] ** 2 + x[3] ** 2) - 1e-3 * u * u
        assert r == pytest.approx(expected, rel=1e-12, abs=1e-15)
        assert info["torque"][0] == u and not term and not trunc
        prev = u
    assert prev == 0.02


def test_zero_torque_falls_with_the_failure_reward_and_lqr_reaches_truncation():
    env = biped.gym.BalanceEnv(model=PAPER, max_steps=150, set=["randomize.push.probability=0"])
    env.reset(seed=2)
    for k in range(150):
        obs, r, term, trunc, info = env.step([0.0])
        if term:
            break
    assert term and not trunc and r == -1.0 and k < 149
    th1, th2 = info["state"][:2]
    assert abs(th1) > 0.209 or abs(th2) > 0.1046  # outside the config's failure bounds
    with pytest.raises(biped.InputError, match="after the episode ended"):
        env.step([0.0])

    lqr = biped.lqr(PAPER)
    obs, _ = env.reset(seed=2)
    steps = 0
    while True:
        obs, r, term, trunc, _ = env.step(lqr.act(obs)[:1])
        steps += 1
        if term or trunc:
            break
    assert trunc and not term and steps == 150 == env.max_steps


def test_scenario_phase_schedule_and_episode_length():
    env = biped.gym.BalanceEnv(model=PAPER, scenario=SCENARIO)
    assert env.max_steps == 250  # 5 s at 20 ms
    lqr = biped.lqr(PAPER)
    obs, _ = env.reset(seed=4)
    masses = [obs[4]]
    done = False
    while not done:
        obs, r, term, trunc, info = env.step(lqr.act(obs)[:1])
        masses.append(obs[4])
        done = term or trunc
    assert trunc  # LQR balances the 4 -> 8.5 kg transition
    assert masses[0] == 4.0 and masses[-1] == 8.5
    assert masses[40] == 4.0 and 4.0 < masses[63] < 8.5  # the ramp from t = 1 s over 0.5 s
    assert info["trunk_mass"] == 8.5


def test_uncertainty_draws_a_plant_per_episode_from_the_covariance():
    cal = biped.Model.load(CALIBRATED)
    env = biped.gym.BalanceEnv(model=cal, uncertainty=IDENTIFY_JSON)
    fitted = json.load(open(IDENTIFY_JSON))["parameters"]
    draws = []
    for seed in range(40):
        env.reset(seed=seed)
        pm = env.episode_info()["plant_model"]
        draws.append([pm[k] for k in ("ankle.stiffness", "ankle.damping", "knee.damping")])
    draws = np.array(draws)
    assert len({tuple(d) for d in draws}) == 40  # a new plant every episode
    for i, k in enumerate(("ankle.stiffness", "ankle.damping", "knee.damping")):
        v, se = fitted[k]["value"], fitted[k]["std_error"]
        # mean within 4 standard errors of the mean of 40 draws; spread of the order of se
        assert abs(draws[:, i].mean() - v) < 4 * se / np.sqrt(40) + 1e-12, k
        assert 0.5 * se < draws[:, i].std() < 1.6 * se, k
    env.reset(seed=3)
    a = env.episode_info()["plant_model"]
    env.reset(seed=3)
    assert env.episode_info()["plant_model"] == a


def test_an_agent_trained_elsewhere_balances_in_the_env():
    # The shipped policy commands torques between its levels (actions.readout: parabolic).
    env = biped.gym.BalanceEnv(model=PAPER, action="continuous", max_steps=200)
    pol = biped.load_policy(POLICY)
    obs, _ = env.reset(seed=11)
    pol.reset()
    total, done = 0.0, False
    while not done:
        u = pol.act(obs)[0]
        obs, r, term, trunc, _ = env.step([u])
        total += r
        done = term or trunc
    assert trunc and total > -1.0


def test_bad_arguments_name_what_is_wrong():
    with pytest.raises(biped.InputError, match="action 'torque'"):
        biped.gym.BalanceEnv(model=PAPER, action="torque")
    with pytest.raises(biped.InputError, match="step\\(\\) before reset"):
        biped.gym.BalanceEnv(model=PAPER).step([0.0])
    with pytest.raises(biped.InputError, match="nope.yaml"):
        biped.gym.BalanceEnv(model=PAPER, scenario="nope.yaml")
    env = biped.gym.BalanceEnv(model=PAPER, action="discrete")
    env.reset(seed=0)
    with pytest.raises(biped.InputError, match="action 27 outside 0..26"):
        env.step(27)


def test_simbody_and_twin_environments_agree():
    kw = dict(model=PAPER, set=["randomize.push.probability=0"], max_steps=25)
    twin, ref = biped.gym.BalanceEnv(plant="analytic", **kw), biped.gym.BalanceEnv(plant="simbody", **kw)
    a, _ = twin.reset(seed=8)
    b, _ = ref.reset(seed=8)
    assert np.array_equal(a, b)  # the same draw of the initial state
    lqr = biped.lqr(PAPER)
    for _ in range(25):
        u = lqr.act(a)[:1]
        a, ra, ta, tra, _ = twin.step(u)
        b, rb, tb, trb, _ = ref.step(u)
        assert np.max(np.abs(a - b)) < 1e-5 and (ta, tra) == (tb, trb)
    assert tra and trb


def test_with_gymnasium_importable_the_env_is_a_gymnasium_env(tmp_path):
    # A stand-in gymnasium package (Debian has none): BalanceEnv must subclass its Env,
    # call its reset(seed=...) and build its spaces.
    pkg = tmp_path / "gymnasium"
    pkg.mkdir()
    (pkg / "__init__.py").write_text(
        "from . import spaces\n"
        "class Env:\n"
        "    seeded = []\n"
        "    def reset(self, *, seed=None, options=None):\n"
        "        Env.seeded.append(seed)\n")
    (pkg / "spaces.py").write_text(
        "import numpy as np\n"
        "class Box:\n"
        "    def __init__(self, low, high, shape, dtype):\n"
        "        self.low = np.broadcast_to(low, shape).astype(dtype)\n"
        "        self.high = np.broadcast_to(high, shape).astype(dtype)\n"
        "        self.shape, self.dtype = shape, np.dtype(dtype)\n"
        "    def seed(self, s=None):\n"
        "        self.rng = np.random.default_rng(s)\n"
        "    def sample(self):\n"
        "        return self.rng.uniform(np.maximum(self.low, -1e3), np.minimum(self.high, 1e3))\n"
        "    def contains(self, x):\n"
        "        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))\n"
        "class Discrete:\n"
        "    def __init__(self, n):\n"
        "        self.n = n\n"
        "    def seed(self, s=None):\n"
        "        pass\n")
    code = ("import sys, numpy as np, gymnasium, biped.gym\n"
            "env = biped.gym.BalanceEnv(model='models/paper_biped.yaml')\n"
            "assert isinstance(env, gymnasium.Env)\n"
            "assert type(env.action_space) is gymnasium.spaces.Box\n"
            "assert type(biped.gym.BalanceEnv(model='models/paper_biped.yaml', action='discrete').action_space)"
            " is gymnasium.spaces.Discrete\n"
            "obs, info = env.reset(seed=5)\n"
            "assert gymnasium.Env.seeded == [5]\n"
            "assert env.observation_space.contains(env.step(env.action_space.sample())[0])\n"
            "print('ok')\n")
    env = dict(os.environ, PYTHONPATH=f"{tmp_path}{os.pathsep}{os.environ.get('PYTHONPATH', '')}")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert p.returncode == 0 and p.stdout.strip() == "ok", p.stderr


def test_the_env_steps_the_scenario_runners_plant():
    # From the scenario's own initial state, the LQR in the environment follows the
    # trajectory biped.scenario simulates, bit for bit (same plant, phase schedule, actuation),
    # with the training config's own draws (pushes, lag, delay) off.
    env = biped.gym.BalanceEnv(model=PAPER, scenario=SCENARIO,
                               set=["randomize.push.probability=0", "randomize.lag=[0,0]", "randomize.delay=[0,0]"])
    ref = biped.scenario(PAPER, SCENARIO, "lqr", plant="analytic")["trajectory"]
    lqr = biped.lqr(PAPER)
    obs, _ = env.reset(seed=0, options={"x0": [0.03, -0.02, 0.0, 0.0]})
    assert np.array_equal(obs[:4], [0.03, -0.02, 0.0, 0.0])
    k, done = 0, False
    while not done:
        obs, r, term, trunc, info = env.step(lqr.act(obs)[:1])
        k += 1
        done = term or trunc
        got = np.r_[info["state"], info["trunk_mass"]]
        want = np.array([ref[c][k] for c in ("theta1", "theta2", "omega1", "omega2", "trunk_mass")])
        assert np.array_equal(got[:4], want[:4]), k  # the same operations: the same bits
        # the mass at the plant's clock (the runner's row time k dt may differ in the last bit)
        assert got[4] == pytest.approx(want[4], rel=1e-12), k
        assert info["torque"][0] == pytest.approx(ref["tau1"][k - 1], abs=1e-9)
    assert trunc and k == 250 == ref["time"].size - 1


def test_a_config_file_sets_levels_reward_and_length():
    # The paper's configuration: two levels (±10 N m), reward 0 per step and −1 on failure.
    env = biped.gym.BalanceEnv(model=PAPER, config="models/training/paper.yaml", action="discrete")
    assert env.levels == [(-10.0, 0.0), (10.0, 0.0)] and env.action_space.n == 2 and env.max_steps == 500
    obs, _ = env.reset(seed=1)
    rewards = []
    for k in range(500):
        obs, r, term, trunc, _ = env.step(k % 2)  # bang-bang, alternating
        rewards.append(r)
        if term or trunc:
            break
    assert all(r == 0.0 for r in rewards[:-1]) and rewards[-1] in (0.0, -1.0)
    assert (rewards[-1] == -1.0) == term


def test_sensor_noise_and_randomized_pushes_are_what_the_files_say():
    # noisy_sensors.yaml: sigma 0.002 rad on the angles, 0.05 rad/s on the rates.
    env = biped.gym.BalanceEnv(model=PAPER, scenario="models/scenarios/noisy_sensors.yaml",
                               set=["randomize.push.probability=0"])
    lqr = biped.lqr(PAPER)
    err = []
    obs, _ = env.reset(seed=6)
    for _ in range(250):
        e = obs[:4] - env.state
        err.append(e)
        obs, r, term, trunc, _ = env.step(lqr.act(obs)[:1])
        if term or trunc:
            break
    sd = np.std(np.array(err), axis=0)
    assert np.allclose(sd, [0.002, 0.002, 0.05, 0.05], rtol=0.15), sd
    assert env.episode_info()["sensor_sigma"] == [0.002, 0.002, 0.05, 0.05]

    # The default config: a push in 30 % of episodes, |J| up to 0.8 N s over 0.1 s, from 0.5 to 8 s.
    env = biped.gym.BalanceEnv(model=PAPER)
    pushes = []
    for seed in range(60):
        env.reset(seed=seed)
        pushes += env.episode_info()["pushes"]
    assert 8 <= len(pushes) <= 30
    for start, end, force in pushes:
        assert 0.5 <= start <= 8.0 and end - start == pytest.approx(0.1)
        assert 0 < abs(force) * 0.1 <= 0.8 + 1e-12
