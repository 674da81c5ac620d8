"""Identify a log, train on the calibrated model and its error bars, evaluate.

From the repository root after `make build`:
    PYTHONPATH=build/python python3 examples/python/identify_train_evaluate.py [--episodes N] [--out DIR]

1. Fits the ankle's spring and damper and the knee's damper of models/paper_biped.yaml
   to the example log calibration/paper_k2.5_seed1.csv (a robot with k = 2.5 N m/rad,
   c = 0.15 and 0.03 N m s/rad) and writes the calibrated model and identify.json.
2. Trains a Q-learning policy on the calibrated model, each episode's plant drawn from
   the fit's values and covariance (uncertainty=identify.json).
3. Evaluates it and the LQR on the calibrated twin, same seed, same episodes.
"""
import argparse
import os
import tempfile

import biped


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=40,
                    help="training episodes, each after one planning sweep (the default config: 400)")
    ap.add_argument("--out", default=None, help="directory for the calibrated model, identify.json, policy")
    a = ap.parse_args()
    out = a.out or tempfile.mkdtemp(prefix="biped_example_")
    os.makedirs(out, exist_ok=True)

    prior = biped.Model.load("models/paper_biped.yaml")
    fit = biped.identify(["calibration/paper_k2.5_seed1.csv"], prior,
                         fit=["ankle.stiffness", "ankle.damping", "knee.damping"])
    for name, value in fit.values.items():
        lo, hi = fit.intervals[name]
        print(f"{name} = {value:.4g} (95 % interval {lo:.4g} .. {hi:.4g})")
    print("validation:", "passed" if fit.validation["passed"] else "failed")
    calibrated = fit.calibrated
    calibrated.save(os.path.join(out, "calibrated.yaml"), header="calibrated by examples/python")
    fit.write_report(os.path.join(out, "report"))
    identify_json = os.path.join(out, "report", "identify.json")

    policy = biped.train(calibrated, set=[f"episodes={a.episodes}", "check.every=20"],
                         uncertainty=identify_json, seed=1)
    policy.save(os.path.join(out, "policy.qtable"))
    print(f"trained {a.episodes} episodes on plants drawn from {identify_json}")

    for name, controller in [("q-policy", policy), ("lqr", "lqr")]:
        r = biped.evaluate(calibrated, controller, episodes=50, seed=1000, plant="analytic")
        print(f"{name}: success rate {r['success_rate']:.2f} over {r['episodes']} episodes of "
              f"{r['duration']:g} s, mean balance time {r['mean_balance_time']:.2f} s")
    print("wrote", out)


if __name__ == "__main__":
    main()
