# The jobs from Python give the CLI's numbers: same seed, same bytes or the same JSON,
# field by field, against the real program.
import csv
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import biped
from conftest import CALIBRATED, IDENTIFY_JSON, PAPER, POLICY, cli, read_json

TRAIN_SET = ["episodes=300", "progress_every=100", "checkpoint_every=0", "check.every=150",
             "check.episodes=10", "learning.planning.every=100",
             "learning.planning.horizon=1"]  # 3 one-step planning sweeps


def read_csv_columns(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    return {h: np.array([float(r[i]) for r in body]) for i, h in enumerate(head)}


def without_timings(j):
    """The JSON without its wall-clock "seconds" entries (the only field that differs by run)."""
    if isinstance(j, dict):
        return {k: without_timings(v) for k, v in j.items() if k != "seconds"}
    if isinstance(j, list):
        return [without_timings(v) for v in j]
    return j


def test_evaluate_equals_cli_json_field_by_field(tmp_path):
    out = tmp_path / "eval.json"
    cli("evaluate", "--model", PAPER, "--policy", POLICY, "--episodes", "20", "--seed", "1000", "--json", str(out))
    expected = read_json(out)
    m = biped.Model.load(PAPER)
    r = biped.evaluate(model=m, policy=POLICY, episodes=20, seed=1000)
    assert list(r) == list(expected)
    for k in expected:
        assert r[k] == expected[k], k
    # Worker threads (the GIL released) give the same numbers as one.
    kw = dict(model=m, policy=POLICY, episodes=20, seed=1000, plant="analytic")
    assert biped.evaluate(threads=2, **kw) == biped.evaluate(threads=1, **kw)
    # A policy object and a policy path are the same controller.
    again = biped.evaluate(model=m, policy=biped.load_policy(POLICY), episodes=20, seed=1000)
    assert again == r


def test_simulate_equals_cli_trajectory(tmp_path):
    out = tmp_path / "sim.csv"
    cli("simulate", "--model", PAPER, "--controller", "lqr", "--plant", "analytic", "--duration", "2",
        "--initial", "0.05,0,0,0", "--out", str(out))
    expected = read_csv_columns(out)
    tr = biped.simulate(PAPER, policy="lqr", x0=[0.05, 0, 0, 0], duration=2.0, plant="analytic",
                        out=str(tmp_path / "py.csv"))
    assert set(tr) == set(expected)
    for k, v in expected.items():
        assert np.array_equal(tr[k], v), k
    with open(out, "rb") as a, open(tmp_path / "py.csv", "rb") as b:
        assert a.read() == b.read()


def test_record_and_identify_equal_cli(tmp_path):
    log = tmp_path / "log.csv"
    cli("record", "--model", PAPER, "--plant", "analytic", "--duration", "6", "--seed", "4", "--out", str(log))
    rec = biped.record(PAPER, duration=6.0, seed=4, plant="analytic", out=str(tmp_path / "py.csv"))
    with open(log, "rb") as a, open(tmp_path / "py.csv", "rb") as b:
        assert a.read() == b.read()
    assert rec["measured"]["time"].size == rec["truth"]["time"].size > 1000
    assert np.max(np.abs(rec["measured"]["theta1"] - rec["truth"]["theta1"])) < 0.02  # 2 mrad noise

    fit = "ankle.stiffness,ankle.damping"
    report = tmp_path / "report"
    cli("identify", "--model", PAPER, "--log", str(log), "--fit", fit, "--method", "equation",
        "--out", str(tmp_path / "cal.yaml"), "--report", str(report))
    expected = read_json(report / "identify.json")
    r = biped.identify([str(log)], PAPER, fit=fit.split(","), method="equation")
    assert without_timings(r.json()) == without_timings(expected)
    assert set(r.values) == {"ankle.stiffness", "ankle.damping"}
    for k, v in r.values.items():
        assert v == expected["parameters"][k]["value"]
        lo, hi = r.intervals[k]
        assert lo < v < hi and r.std_errors[k] > 0
    names, cov = r.covariance
    assert names == expected["covariance"]["parameters"] and cov.shape == (2, 2)
    assert np.allclose(np.sqrt(np.diag(cov)), [r.std_errors[n] for n in names], rtol=1e-9)
    assert r.validation == expected["validation"]
    # Output error too (the default method: equation error, then output error from it and from the prior).
    cli("identify", "--model", PAPER, "--log", str(log), "--fit", fit, "--out", str(tmp_path / "cal2.yaml"),
        "--report", str(tmp_path / "report2"))
    both = biped.identify([str(log)], PAPER, fit=fit)
    assert without_timings(both.json()) == without_timings(read_json(tmp_path / "report2" / "identify.json"))
    assert both.json()["method"] == "both"
    with pytest.raises(biped.InputError, match="prior"):
        biped.identify([str(log)], PAPER, fit=fit, prior_sigma="knee.mass=0.1")
    # The log as columns in memory (record's arrays) gives the same fit as its file.
    mem = biped.identify([rec["measured"]], PAPER, fit=fit, method="equation")
    assert mem.values == r.values and mem.std_errors == r.std_errors
    with pytest.raises(biped.InputError, match=r"logs\[0\]: column 'theta1'"):
        biped.identify([{"time": np.arange(30.0), "theta1": np.zeros(29)}], PAPER, fit=fit)
    assert isinstance(r.warnings, list)
    r.write_report(str(tmp_path / "py_report"))
    assert without_timings(read_json(tmp_path / "py_report" / "identify.json")) == without_timings(expected)
    assert (tmp_path / "py_report" / "torque_fit.svg").exists()
    assert r.calibrated["ankle.damping"] == pytest.approx(read_json(report / "identify.json")["parameters"]
                                                          ["ankle.damping"]["value"])
    # Per-log torque offsets, as --log-offsets per_log; refused with output error.
    cli("identify", "--model", PAPER, "--log", str(log), "--fit", fit, "--method", "equation",
        "--log-offsets", "per_log", "--out", str(tmp_path / "cal3.yaml"), "--report", str(tmp_path / "report3"))
    off = biped.identify([str(log)], PAPER, fit=fit, method="equation", log_offsets=True)
    assert without_timings(off.json()) == without_timings(read_json(tmp_path / "report3" / "identify.json"))
    with pytest.raises(biped.InputError, match="log_offsets"):
        biped.identify([str(log)], PAPER, fit=fit, log_offsets=True)
    # Both equations pooled, as --joint-weights pooled; equation error only.
    cli("identify", "--model", PAPER, "--log", str(log), "--fit", fit, "--method", "equation",
        "--joint-weights", "pooled", "--out", str(tmp_path / "cal4.yaml"), "--report", str(tmp_path / "report4"))
    pooled = biped.identify([str(log)], PAPER, fit=fit, method="equation", joint_weights="pooled")
    assert without_timings(pooled.json()) == without_timings(read_json(tmp_path / "report4" / "identify.json"))
    with pytest.raises(biped.InputError, match="pooled_weights"):
        biped.identify([str(log)], PAPER, fit=fit, joint_weights="pooled")
    # Two logs: whether they agree (between_logs), as the CLI writes it; skipped on request.
    two = biped.identify([str(log), rec["measured"]], PAPER, fit=fit, method="equation")
    spread = two.json()["between_logs"]["parameters"]
    assert set(spread) == set(fit.split(",")) and all(len(s["values"]) == 2 for s in spread.values())
    cli("identify", "--model", PAPER, "--log", str(log), "--log", str(log), "--fit", fit, "--method", "equation",
        "--out", str(tmp_path / "cal5.yaml"), "--report", str(tmp_path / "report5"))
    assert "between_logs" in read_json(tmp_path / "report5" / "identify.json")
    skipped = biped.identify([str(log), str(log)], PAPER, fit=fit, method="equation", log_consistency=False)
    assert "between_logs" not in skipped.json()
    cli("identify", "--model", PAPER, "--log", str(log), "--log", str(log), "--fit", fit, "--method", "equation",
        "--no-log-consistency", "--out", str(tmp_path / "cal6.yaml"), "--report", str(tmp_path / "report6"))
    assert without_timings(skipped.json()) == without_timings(read_json(tmp_path / "report6" / "identify.json"))


def test_train_gives_the_cli_policy_bytes(tmp_path):
    args = ["train", "--model", PAPER, "--seed", "3", "--out", str(tmp_path / "run")]
    for s in TRAIN_SET:
        args += ["--set", s]
    cli(*args)
    pol = biped.train(PAPER, set=TRAIN_SET, seed=3)
    with open(tmp_path / "run" / "policy.qtable", "rb") as f:
        assert pol.to_bytes() == f.read()
    # keep_best: the written table is the best checked one (the prior at episode 0 counts).
    assert pol.info["episodes"] in (0, 150, 300) and pol.info["seed"] == 3
    assert list(pol.progress["episode"]) == [100, 200, 300]
    assert [c["episode"] for c in pol.checks] == [0, 150, 300]
    a = pol.act(np.array([0.05, 0.0, 0.0, 0.0, 8.5]))
    assert a.shape == (2,) and a[0] < 0 and a[1] == 0.0  # leaning forward: push back
    pol.save(str(tmp_path / "p.qtable"))
    assert biped.load_policy(str(tmp_path / "p.qtable")).to_bytes() == pol.to_bytes()


def test_train_on_the_identification_uncertainty_warns_and_runs():
    off = ["check.every=0", "check.keep_best=false", "learning.planning.every=0"]
    pol = biped.train(CALIBRATED, set=TRAIN_SET[:3] + off, uncertainty=IDENTIFY_JSON, seed=1)
    assert pol.info["episodes"] == 300
    assert "uncertainty" in pol.info["config_yaml"]
    with pytest.warns(UserWarning, match="in the identification"):
        biped.train(PAPER, set=["episodes=10", "checkpoint_every=0"] + off, uncertainty=IDENTIFY_JSON)


def test_scenario_equals_cli_metrics(tmp_path):
    scen = "models/scenarios/push_recovery.yaml"
    cli("scenario", "--model", PAPER, "--controller", "lqr", "--plant", "analytic", "--scenario", scen,
        "--runs", "4", "--seed", "5", "--out", str(tmp_path / "s"))
    expected = read_json(tmp_path / "s" / "metrics.json")
    r = biped.scenario(PAPER, scen, "lqr", runs=4, seed=5, plant="analytic")
    traj = r.pop("trajectory")
    assert r == expected
    t = read_csv_columns(tmp_path / "s" / "trajectory.csv")
    assert np.array_equal(traj["theta1"], t["theta1"])


def test_robustness_native_equals_cli_and_python_controller_equals_native(tmp_path):
    cli("robustness", "--model", PAPER, "--policy", POLICY, "--plant", "analytic", "--levels", "3",
        "--out", str(tmp_path / "r"))
    expected = read_json(tmp_path / "r" / "robustness.json")
    native = biped.robustness(PAPER, POLICY, levels=3, plant="analytic")
    assert native["scores"] == expected["scores"]["policy"]
    lqr = biped.robustness(PAPER, "lqr", levels=3, plant="analytic")
    assert lqr["scores"] == expected["scores"]["lqr"]

    # The same policy as a Python object: act() and reset() called back from the runner.
    class Agent:
        name = "policy"

        def __init__(self):
            self.p = biped.load_policy(POLICY)
            self.calls = 0

        def act(self, obs):
            self.calls += 1
            return self.p.act(obs)

        def reset(self):
            self.p.reset()

    agent = Agent()
    py = biped.robustness(PAPER, agent, levels=3, plant="analytic")
    assert agent.calls > 1000
    assert py["scores"] == native["scores"]
    assert py["trials"] == native["trials"]


def test_policy_object_bindings_and_a_python_policy_in_a_scenario_batch():
    p = biped.load_policy(POLICY)
    assert p.name == "q-policy+kalman" and p.source == POLICY and p.dt == 0.02  # behind its Kalman filter
    assert len(p.actions) == 27 and p.actions[0] == (-10.0, 0.0)
    obs = np.array([0.02, -0.01, 0.0, 0.0, 6.0])
    p.reset()
    u = p(obs)
    p.reset()
    assert np.array_equal(p.act(obs), u)
    with pytest.raises(biped.InputError, match="only a Q-table policy"):
        biped.lqr(PAPER).save("x.qtable")

    class Wrapped:
        def __init__(self):
            self.p = biped.load_policy(POLICY)

        def act(self, obs):
            return self.p.act(obs)

        def reset(self):
            self.p.reset()

    scen = "models/scenarios/noisy_sensors.yaml"
    robot = biped.Model.load(PAPER, set=["ankle.damping=0.01"])
    native = biped.scenario(PAPER, scen, POLICY, runs=3, seed=2, plant="analytic", plant_model=robot)
    py = biped.scenario(PAPER, scen, Wrapped(), runs=3, seed=2, plant="analytic", plant_model=robot)
    assert native["plant_model_hash"] == robot.hash != native["model_hash"]
    assert native.pop("controller") == "q-policy+kalman" and py.pop("controller") == "python"
    tn, tp = native.pop("trajectory"), py.pop("trajectory")
    assert native == py and np.array_equal(tn["tau1"], tp["tau1"])


def test_python_callable_runs_evaluate_and_scenario():
    k = biped.lqr(PAPER)
    gain = -np.array([k.act(np.r_[np.eye(4)[i], 8.5])[0] for i in range(4)])  # the LQR's ankle row
    fn = lambda obs: -gain @ obs[:4]  # noqa: E731
    a = biped.evaluate(PAPER, fn, episodes=5, seed=2, plant="analytic", duration=3)
    b = biped.evaluate(PAPER, "lqr", episodes=5, seed=2, plant="analytic", duration=3)
    assert a["success_rate"] == b["success_rate"] == 1
    assert a["amplitude_theta1"] == pytest.approx(b["amplitude_theta1"], rel=1e-6)
    assert a["controller"] == "python"
    s = biped.scenario(PAPER, "models/scenarios/dsp_to_ssp.yaml", fn, plant="analytic")
    assert s["survived"] is True and s["trajectory"]["trunk_mass"][-1] == 8.5


def test_errors_arrive_as_python_exceptions():
    with pytest.raises(biped.InputError, match="unknown controller 'nope'"):
        biped.evaluate(PAPER, "nope", episodes=1)
    with pytest.raises(biped.InputError, match="episodes must be >= 1"):
        biped.evaluate(PAPER, "lqr", episodes=0)
    with pytest.raises(biped.InputError, match=r"learning.gammma|gammma"):
        biped.train(PAPER, set=["learning.gammma=0.9"])

    def broken(obs):
        raise ZeroDivisionError("agent bug")

    with pytest.raises(ZeroDivisionError, match="agent bug"):
        biped.evaluate(PAPER, broken, episodes=2, plant="analytic")
    with pytest.raises(biped.InputError, match="return value"):
        biped.evaluate(PAPER, lambda obs: "x", episodes=1, plant="analytic")


LONG_CALLS = {
    "train": "biped.train('models/paper_biped.yaml', set=['episodes=5000000', 'check.every=0', "
             "'check.keep_best=false', 'checkpoint_every=0', 'progress_every=100', "
             "'learning.planning.every=0'])",
    "evaluate": "biped.evaluate('models/paper_biped.yaml', 'lqr', episodes=100000)",
    "simulate": "biped.simulate('models/paper_biped.yaml', 'lqr', duration=20000.0)",
}


@pytest.mark.parametrize("job", sorted(LONG_CALLS))
def test_ctrl_c_stops_a_long_call(job):
    code = ("import biped, sys\n"
            "print('start', flush=True)\n"
            "try:\n"
            f"    {LONG_CALLS[job]}\n"
            "except KeyboardInterrupt:\n"
            "    print('interrupted', flush=True); sys.exit(3)\n")
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, env=os.environ.copy())
    assert p.stdout.readline().strip() == "start"
    time.sleep(0.7)
    t0 = time.monotonic()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=60)
    assert p.returncode == 3 and "interrupted" in out
    assert time.monotonic() - t0 < 5.0
