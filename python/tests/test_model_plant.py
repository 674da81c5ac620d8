# biped.Model and biped.Plant: the library's model file and plants from Python.
import numpy as np
import pytest

import biped
from conftest import FRICTIONLESS, PAPER


def test_model_load_get_set_save_roundtrip(tmp_path):
    m = biped.Model.load(PAPER)
    assert m["ankle.torque_limit"] == 10.0
    assert m.get("trunk.mass") == 8.5
    assert m.fields()["phase.trunk_mass_double_support"] == 4.0
    m.set("ankle.damping", 0.02)
    m["knee.damping"] = 0.003
    out = tmp_path / "m.yaml"
    m.save(str(out))
    back = biped.Model.load(str(out))
    assert back == m and back["ankle.damping"] == 0.02 and back["knee.damping"] == 0.003
    assert back.hash == m.hash != biped.Model.load(PAPER).hash
    assert m.differing_fields(biped.Model.load(PAPER)) == ["ankle.damping", "knee.damping"]
    # Overrides of any field, as --set.
    t = biped.Model.load(PAPER, set=["phase.schedule=state", "trunk.mass=6"])
    assert t["trunk.mass"] == 6.0
    assert "schedule: state" in t.to_yaml()
    assert "schedule: state" in m.with_set(["phase.schedule=state"]).to_yaml()


def test_model_errors_are_one_line_and_name_file_and_key():
    m = biped.Model.load(PAPER)
    with pytest.raises(biped.InputError) as e:
        m.set("ankle.damping", -1.0)
    msg = str(e.value)
    assert "\n" not in msg and PAPER in msg and "ankle.damping" in msg
    assert m["ankle.damping"] == 0.001  # unchanged
    with pytest.raises(ValueError, match="no model field 'ankle.dampingg'"):
        m.set("ankle.dampingg", 1.0)
    with pytest.raises(biped.InputError, match=r"inline.yaml:7: unknown key 'knee.dampnig'"):
        biped.Model.parse(FRICTIONLESS.replace("knee: {stiffness: 0, damping", "knee: {stiffness: 0, dampnig"),
                          "inline.yaml")
    with pytest.raises(biped.InputError, match="nope.yaml"):
        biped.Model.load("nope.yaml")


def test_frictionless_twin_conserves_energy_and_matches_simbody():
    m = biped.Model.parse(FRICTIONLESS, "frictionless.yaml")
    twin = biped.Plant(m, "analytic", accuracy=1e-9)
    ref = biped.Plant(m, "simbody", accuracy=1e-9)
    x0 = [0.05, -0.02, 0.0, 0.1]
    twin.reset(x0)
    ref.reset(x0)
    e0 = twin.energy
    for _ in range(25):  # 0.5 s of free fall from near upright (to |theta2| ~ 2 rad)
        applied = twin.step(0.0, 0.02)
        ref.step([0.0, 0.0], 0.02)
    assert np.allclose(applied, 0.0)
    assert twin.time == pytest.approx(0.5)
    assert abs(twin.energy - e0) < 1e-8 * abs(e0)
    assert np.max(np.abs(twin.state - ref.state)) < 1e-5
    assert abs(twin.state[0]) > 0.05  # it did fall away from upright


def test_step_clamps_to_the_torque_limit_and_linearize_is_unstable_upright():
    p = biped.Plant(biped.Model.load(PAPER), "analytic")
    p.reset(np.zeros(4))
    applied = p.step([50.0, 3.0], 0.02)  # ankle limit 10 N m, passive knee
    assert list(applied) == [10.0, 0.0]
    p.reset(np.zeros(4))
    lin = p.linearize(dt=0.02)
    A, B = lin["A"], lin["B"]
    assert A.shape == (4, 4) and B.shape == (4, 2) and lin["Ad"].shape == (4, 4)
    assert lin["unstable_poles"] and lin["unstable_poles"][0] > 0  # the inverted pendulum
    # A agrees with a central difference of the plant's own derivative.
    dx = np.array([1e-6, 0, 0, 0])
    col = (p.derivative(dx, 0.0) - p.derivative(-dx, 0.0)) / 2e-6
    assert np.allclose(A[:, 0], col, rtol=1e-5, atol=1e-6)
    assert B[2, 1] == 0.0 or abs(B[2, 0]) > 0  # the ankle drives omega1
    with pytest.raises(biped.InputError, match="4 numbers"):
        p.reset([0.0, 0.0])


def test_rng_is_the_librarys_deterministic_stream():
    a, b = biped.Rng.stream(7, 1, 3), biped.Rng.stream(7, 1, 3)
    xs = [a.uniform() for _ in range(5)]
    assert xs == [b.uniform() for _ in range(5)]
    assert all(0 <= x < 1 for x in xs)
    assert biped.Rng.stream(7, 1, 4).uniform() != xs[0]


def test_remaining_model_and_plant_bindings():
    m = biped.Model.load(PAPER)
    m.validate()
    c = m.copy()
    c["trunk.mass"] = 6.0
    assert m["trunk.mass"] == 8.5 and c["trunk.mass"] == 6.0  # a copy, not a view
    assert m.initial_trunk_mass == 8.5 and m.control_dt == 0.02 and m.source == PAPER
    assert PAPER in repr(m)
    assert biped.data_file(PAPER) == PAPER  # found here first
    assert biped.ROBUSTNESS_CATEGORIES[0] == "model" and len(biped.ROBUSTNESS_CATEGORIES) == 6
    p = biped.Plant(m, "analytic")
    assert p.name == "analytic" and biped.Plant(m, "simbody").name == "simbody" and p.model == m
    # A push toward +x makes the body lean further toward +x than without it.
    free = biped.Plant(m, "analytic")
    for plant, force in ((p, 20.0), (free, 0.0)):
        plant.reset(np.zeros(4))
        plant.set_body_force(force)
        for _ in range(5):
            plant.step(0.0, 0.02)
    assert p.trunk_mass == 8.5
    assert np.all(free.state == 0.0)  # upright is an equilibrium
    assert p.state[1] > 0 and p.state[3] > 0
