"""Per-step cost of biped.gym.BalanceEnv.step on the twin, beside a plain Python loop.

Run from the repository root after `make build`:
    PYTHONPATH=build/python python3 tests/bench/bench_env.py [--steps N]
Rows (microseconds per step, best of --repeat runs):
  env.step          BalanceEnv.step(action) from Python, the agent a NumPy dot product
  core.step         the C++ core's step called directly (no gym.py wrapper)
  C++ only          the same steps timed inside C++ (EnvCore.time_steps: no Python call)
  numpy loop        a plain Python loop of the same agent and a linear model step in NumPy
  agent alone       the loop of env.step without the step: the agent's dot product only
The agent is the model's LQR gain (read off biped.lqr), so episodes last to truncation.
"""
import argparse
import time

import numpy as np

import biped
import biped.gym


def best(fn, repeat):
    return min(fn() for _ in range(repeat))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=200000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--model", default="models/paper_biped.yaml")
    a = ap.parse_args()
    n = a.steps

    # Nominal plant, no pushes: the twin's step itself is what is measured.
    env = biped.gym.BalanceEnv(model=a.model, set=["randomize.push.probability=0"])
    lqr = biped.lqr(env.model)
    k = np.array([-lqr.act(np.r_[np.eye(4)[i], 8.5])[0] for i in range(4)])

    def env_loop():
        obs, _ = env.reset(seed=1)
        act = np.zeros(1)
        t0 = time.perf_counter()
        for _ in range(n):
            act[0] = -k @ obs[:4]
            obs, r, term, trunc, info = env.step(act)
            if term or trunc:
                obs, _ = env.reset()
        return (time.perf_counter() - t0) / n

    core = env._core

    def core_loop():
        obs = core.reset(1, 0)
        ep = 0
        t0 = time.perf_counter()
        for _ in range(n):
            obs, r, term, trunc, info = core.step(float(-k @ obs[:4]))
            if term or trunc:
                ep += 1
                obs = core.reset(1, ep)
        return (time.perf_counter() - t0) / n

    def cxx_only():
        return core.time_steps(n, list(k), 1)

    lin = biped.Plant(env.model, "analytic").linearize(dt=env.dt)
    ad, bd = lin["Ad"], lin["Bd"][:, 0]

    def numpy_loop():
        x = np.array([0.03, 0.0, 0.0, 0.0])
        t0 = time.perf_counter()
        for _ in range(n):
            u = -k @ x
            x = ad @ x + bd * u
        return (time.perf_counter() - t0) / n

    def agent_only():
        obs = core.reset(1, 0)
        act = np.zeros(1)
        t0 = time.perf_counter()
        for _ in range(n):
            act[0] = -k @ obs[:4]
        return (time.perf_counter() - t0) / n

    rows = [("env.step (BalanceEnv, Python call)", env_loop), ("core.step (C++ core from Python)", core_loop),
            ("C++ only (EnvCore.time_steps)", cxx_only), ("numpy loop (agent + linear model)", numpy_loop),
            ("agent alone (no step)", agent_only)]
    print(f"{n} steps on the twin ({a.model}), best of {a.repeat}:")
    for name, fn in rows:
        print(f"  {name:38s} {best(fn, a.repeat) * 1e6:7.3f} us/step")


if __name__ == "__main__":
    main()
