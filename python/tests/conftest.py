# Shared fixtures of the Python tests: run from the repository root (ctest does), with
# the package on PYTHONPATH and the CLI program in BIPED_EXE.
import json
import os
import subprocess

import pytest

ROOT = os.environ.get("BIPED_SOURCE_DIR", os.getcwd())
EXE = os.environ.get("BIPED_EXE", os.path.join(ROOT, "build", "biped"))
PAPER = "models/paper_biped.yaml"
POLICY = "models/training/default_policy.qtable"
IDENTIFY_JSON = "calibration/paper_k2.5_seed1_report/identify.json"
CALIBRATED = "calibration/paper_k2.5_seed1_calibrated.yaml"

# A small model written inline: the twin without springs, dampers or friction, so its
# energy is conserved without a controller.
FRICTIONLESS = """
gravity: 9.81
control_dt: 0.02
shank: {length: 0.4, mass: 1.0, com: 0.2, inertia: 0.01}
trunk: {length: 0.3, mass: 5.0, com: 0.3, inertia: 0.05}
ankle: {stiffness: 0, damping: 0, coulomb: 0, armature: 0, torque_limit: 20}
knee: {stiffness: 0, damping: 0, coulomb: 0, armature: 0, torque_limit: 0}
"""


@pytest.fixture(autouse=True)
def _at_root(monkeypatch):
    monkeypatch.chdir(ROOT)


def cli(*args, cwd=None):
    """Runs the biped program; returns its stdout (raises with its stderr on failure)."""
    p = subprocess.run([EXE, *args], cwd=cwd or ROOT, capture_output=True, text=True)
    if p.returncode != 0:
        raise AssertionError(f"biped {' '.join(args)} failed: {p.stderr}")
    return p.stdout


def read_json(path):
    with open(path) as f:
        return json.load(f)
