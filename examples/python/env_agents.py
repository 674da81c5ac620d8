"""One BalanceEnv loop, a random agent against a hand-written one, then the hand-written
agent in the robustness benchmark beside the LQR.

From the repository root after `make build`:
    PYTHONPATH=build/python python3 examples/python/env_agents.py

The environment is the calibrated robot with its error bars: each episode's plant is
drawn from identify.json, and the scenario file's phase schedule (4 -> 8.5 kg at
t = 1 s) and the training config's reward, failure bounds and episode length apply. The
training config's lag and delay draws are set to 0: the hand-written gain has no margin
designed for them (the Q-learning is trained under them).
"""
import numpy as np

import biped
import biped.gym

MODEL = "calibration/paper_k2.5_seed1_calibrated.yaml"
IDENTIFY = "calibration/paper_k2.5_seed1_report/identify.json"
SCENARIO = "models/scenarios/dsp_to_ssp.yaml"


class HandWritten:
    """Full-state feedback written by hand: about the LQR's gain, rounded, with no model.

    The ankle turns the trunk's lean back (the trunk angle's large gain) while the shank
    goes the other way (the small gain of opposite sign), damped on both rates.
    """

    name = "hand-written"
    gain = np.array([-5.0, 40.0, 3.0, 4.0])  # u = gain . x: N m per rad, rad, rad/s, rad/s

    def act(self, obs):
        return float(np.clip(self.gain @ obs[:4], -10.0, 10.0))

    def reset(self):
        pass


def run(env, agent, episodes, seed):
    lengths, returns = [], []
    obs, _ = env.reset(seed=seed)
    for _ in range(episodes):
        total, steps, done = 0.0, 0, False
        while not done:
            action = env.action_space.sample() if agent is None else np.array([agent.act(obs)])
            obs, reward, terminated, truncated, _ = env.step(action)
            total += reward
            steps += 1
            done = terminated or truncated
        lengths.append(steps)
        returns.append(total)
        obs, _ = env.reset()
    return np.mean(lengths), np.mean(returns)


def main():
    env = biped.gym.BalanceEnv(model=MODEL, uncertainty=IDENTIFY, scenario=SCENARIO,
                               set=["randomize.lag=[0,0]", "randomize.delay=[0,0]"])
    print(f"episodes of at most {env.max_steps} steps of {env.dt} s; action {env.action_space}")
    for name, agent in [("random", None), ("hand-written", HandWritten())]:
        length, ret = run(env, agent, episodes=20, seed=0)
        print(f"{name:13s} mean episode length {length:6.1f} steps, mean return {ret:8.4f}")

    # The same agent judged on the robustness battery, beside the LQR (quick: 5 levels).
    model = biped.Model.load(MODEL)
    for controller in [HandWritten(), "lqr"]:
        r = biped.robustness(model, controller, scenario=SCENARIO, quick=True, plant="analytic")
        scores = ", ".join(f"{k} {v:.2f}" for k, v in r["scores"].items())
        print(f"robustness {r['controller']}: {scores}")


if __name__ == "__main__":
    main()
