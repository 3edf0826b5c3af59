"""Measurements through the bindings: the cross-joint contact sum and the
measurement-circle stresses as dicts, with the values of a pair worked out by hand, and input
errors as EngineError. The engine's own tests (crates/dem2d/tests/measure.rs) cover the physics
in depth; here the numbers check that every field arrives, with its sign."""

import numpy as np
import pytest

from jointlab.engine import EngineError, World

R = 0.01
LOAD = (-20.0, -50.0)  # applied to the upper disc (N/m): pushes it down and to the left


def pressed_pair():
    """Disc 0 at (0, -R), fixed; disc 1 at (0, R), free to translate, above a horizontal joint
    y = 0, loaded with LOAD. Joint law sj_kn 1e10 Pa/m, sj_ks 5e9 Pa/m, friction 0.8: the
    shear 20 N/m stays below 0.8 * 50 N/m, so the joint holds the disc at rest, and the force
    on it by the lower disc is -LOAD = (20, 50) N/m."""
    w = World(np.array([[0.0, -R], [0.0, R]]), np.full(2, R))
    w.define_law("rock", "linear", kn=1e8, ks=5e7, fric=0.5)
    w.define_law("joint", "smooth_joint", sj_kn=1e10, sj_ks=5e9, sj_fric=0.8)
    w.set_default_law("rock")
    j = w.add_joint(np.array([[-1.0, 0.0], [1.0, 0.0]]), "joint")
    w.fix([0])
    w.fix([1], x=False, y=False, rotation=True)
    w.set_applied_load(1, LOAD)
    # Local damping 0.7 brings the residual force to rounding level well within 4000 steps.
    w.cycle(4000)
    return w, j


def test_joint_contact_sum_of_a_pressed_pair():
    w, j = pressed_pair()
    s = w.joint_contact_sum(j)
    assert set(s) == {
        "force_x",
        "force_y",
        "normal",
        "shear",
        "contacts",
        "smooth",
        "other",
        "bonded",
    }
    # Global force on side 2 (the upper disc) by side 1: -LOAD at rest, to rounding.
    assert s["force_x"] == pytest.approx(20.0, abs=1e-7)
    assert s["force_y"] == pytest.approx(50.0, abs=1e-7)
    # Normal along the joint normal (0, 1), compression positive; shear along the polyline's
    # direction (+x). The contact's joint frame is stored in f32 (~6e-8 rad), hence 1e-5 N/m.
    assert s["normal"] == pytest.approx(50.0, abs=1e-5)
    assert s["shear"] == pytest.approx(20.0, abs=1e-5)
    assert (s["contacts"], s["smooth"], s["other"], s["bonded"]) == (1, 1, 0, 0)


def test_measure_stress_of_a_pressed_pair():
    """A circle of radius 3R holds both discs whole, so 1 - n = 2 R^2 / (3R)^2, and the two
    discs' sums add up to -(x_up - x_low) (x) F with F = (20, 50) the force on the upper disc:
    sigma = d sym(d (x) F) / (pi (3R)^2), compression positive, sxy > 0 like the shear sum."""
    w, _ = pressed_pair()
    far = [10.0, 10.0]
    m = w.measure_stress(np.array([[0.0, 0.0], far]), 3 * R)
    assert set(m) == {"sxx", "syy", "sxy", "porosity", "coordination", "count"}
    assert all(isinstance(v, np.ndarray) and v.shape == (2,) for v in m.values())
    d = w.positions[1] - w.positions[0]
    f = np.array([20.0, 50.0])
    area = np.pi * 9 * R * R
    assert m["count"].tolist() == [2, 0]
    assert m["porosity"][0] == pytest.approx(1 - 2 / 9, abs=1e-12)
    assert m["coordination"][0] == 1.0
    assert m["syy"][0] == pytest.approx(d[1] * f[1] / area, rel=1e-6)
    assert m["sxy"][0] == pytest.approx(0.5 * (d[0] * f[1] + d[1] * f[0]) / area, rel=1e-6)
    assert m["sxy"][0] > 0 and m["syy"][0] > 0
    # The upper disc sits ~2e-7 m left of the lower (the joint's elastic shear 20 / (ks A)).
    assert m["sxx"][0] == pytest.approx(d[0] * f[0] / area, rel=1e-6)
    assert -1e-6 < d[0] < 0
    # The far circle holds nothing: zeros, count 0, all void.
    assert (m["sxx"][1], m["syy"][1], m["sxy"][1], m["coordination"][1]) == (0, 0, 0, 0)
    assert m["porosity"][1] == 1.0


def test_bad_measurement_input_raises_engine_error():
    w, j = pressed_pair()
    with pytest.raises(EngineError, match="joint index 1 out of range"):
        w.joint_contact_sum(j + 1)
    for radius in (0.0, -1.0, np.nan, np.inf):
        with pytest.raises(EngineError, match="measurement radius"):
            w.measure_stress(np.zeros((1, 2)), radius)
    with pytest.raises(EngineError, match=r"measurement centres\[1\]\.y"):
        w.measure_stress(np.array([[0.0, 0.0], [0.0, np.nan]]), R)
    with pytest.raises(EngineError, match="centres must have shape"):
        w.measure_stress(np.zeros((2, 3)), R)
    empty = w.measure_stress(np.zeros((0, 2)), R)
    assert all(len(v) == 0 for v in empty.values())
