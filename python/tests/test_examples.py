# The scripts in examples/python/ run to their stated output.
import os
import re
import subprocess
import sys

from conftest import ROOT


def run(script, *args):
    p = subprocess.run([sys.executable, os.path.join(ROOT, "examples", "python", script), *args],
                       cwd=ROOT, capture_output=True, text=True, env=os.environ.copy())
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_identify_train_evaluate(tmp_path):
    out = run("identify_train_evaluate.py", "--episodes", "10", "--out", str(tmp_path))
    truth = {"ankle.stiffness": 2.5, "ankle.damping": 0.15, "knee.damping": 0.03}
    for name, value in truth.items():
        m = re.search(rf"^{re.escape(name)} = \S+ \(95 % interval (\S+) \.\. (\S+)\)$", out, re.M)
        assert m, out
        assert float(m.group(1)) < value < float(m.group(2)), name  # the log's robot inside the interval
    assert "validation: passed" in out
    assert re.search(r"^q-policy: success rate \S+ over 50 episodes", out, re.M)
    for f in ("calibrated.yaml", "policy.qtable", "report/identify.json"):
        assert (tmp_path / f).exists(), f


def test_env_agents():
    out = run("env_agents.py")
    lengths = dict(re.findall(r"^(random|hand-written)\s+mean episode length\s+(\S+) steps", out, re.M))
    assert float(lengths["hand-written"]) == 250.0 > float(lengths["random"])
    assert re.search(r"^robustness hand-written: model \S+, .*mean \S+$", out, re.M)
    assert re.search(r"^robustness lqr: ", out, re.M)
