"""The linear parallel bond through the bindings: install, break in tension at the
tensile strength, read the crack log and bond counts, errors for bad input.

Two touching discs of radius R = 0.01 m, both fully fixed, b pulled away at v = 1 mm/s with a
fixed step dt = 1e-6 s. Bond by the deformability method: kn_b = E_b / (r1 + r2) = 1e9 / 0.02
= 5e10 Pa/m, area A = 2 R = 0.02 m^2 (t = 1 m), so each step lowers Fn_b by kn_b A v dt = 1 N and
raises the tension by 50 Pa: the 1e5 Pa tensile strength is reached after 2000 steps.
"""

import math

import numpy as np
import pytest

from jointlab.engine import CHECKPOINT_FORMAT_VERSION, LAW_KINDS, EngineError, World

R = 0.01
BOND = dict(
    kn=1e6,
    ks=1e6,
    fric=0.5,
    pb_emod=1e9,
    pb_kratio=2.0,
    pb_ten=1e5,
    pb_coh=1e5,
    pb_fa=math.radians(30),
)


def bonded_pair(**extra) -> World:
    w = World(
        np.array([[0.0, 0.0], [2 * R, 0.0]]), np.array([R, R]), local_damping=0.0, timestep=1e-6
    )
    w.define_law("rock", "linear_pbond", **{**BOND, **extra})
    w.set_default_law("rock")
    w.fix([0, 1])
    w.set_velocities(np.array([[0.0, 0.0], [1e-3, 0.0]]))
    assert w.install_bonds("rock") == 1
    return w


def test_kind_and_format_version():
    assert "linear_pbond" in LAW_KINDS
    # 2: the crack log joined the world; 3: joints; 4: the bond-break energy tally
    assert CHECKPOINT_FORMAT_VERSION >= 4


def test_tension_break_and_crack_log():
    w = bonded_pair(pb_mcf=0.0)
    assert w.bond_counts() == (1, 1)
    empty = w.cracks()
    assert len(empty["time"]) == 0 and empty["mode"].dtype == np.uint8
    w.cycle(1990)
    c = w.contacts()
    assert len(c["a"]) == 1  # still bonded although the discs are apart
    assert c["normal_force"][0] == pytest.approx(-1990.0, abs=1e-6)  # tension: negative
    w.cycle(20)
    cr = w.cracks()
    assert len(cr["time"]) == 1
    assert cr["mode"][0] == 0  # tension
    assert (cr["a"][0], cr["b"][0]) == (0, 1)
    assert cr["width"][0] == pytest.approx(2 * R)
    # Within one 50 Pa increment above the strength; compression positive, so negative.
    assert 1e5 <= -cr["normal_stress"][0] < 1e5 + 50.0 + 1e-6
    assert abs(cr["step"][0] + 1 - 2000) <= 1
    # Contact point halfway across the gap, which is step * v dt when the bond breaks.
    assert cr["y"][0] == 0.0
    assert cr["x"][0] == pytest.approx(R + 0.5 * cr["step"][0] * 1e-9, abs=1e-12)
    assert w.bond_counts() == (0, 1)
    # The log survives a checkpoint round trip.
    back = World.from_bytes(w.to_bytes())
    for k, v in back.cracks().items():
        np.testing.assert_array_equal(v, cr[k])


def test_bad_input():
    w = bonded_pair()
    with pytest.raises(EngineError, match="linear_pbond.pb_ten"):
        w.define_law("x", "linear_pbond", **{**BOND, "pb_ten": -1.0})
    with pytest.raises(EngineError, match="linear_pbond.pb_rmul"):
        w.define_law("x", "linear_pbond", **{**BOND, "pb_rmul": 0.0})
    with pytest.raises(EngineError, match="linear_pbond.pb_mcf"):
        w.define_law("x", "linear_pbond", **{**BOND, "pb_mcf": 2.0})
    with pytest.raises(EngineError, match="pb_strength"):
        w.define_law("x", "linear_pbond", **{**BOND, "pb_strength": 1.0})
    w.define_law("plain", "linear", kn=1e6)
    with pytest.raises(EngineError, match="linear_pbond"):
        w.install_bonds("plain")
    with pytest.raises(EngineError, match="gap_tolerance"):
        w.install_bonds("rock", gap_tolerance=float("inf"))
