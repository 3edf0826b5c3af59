"""Joints through the bindings: sides recorded, contacts across a joint
become smooth joints whatever the group table says, checking can be switched off, bad
polylines raise EngineError."""

import numpy as np
import pytest

from jointlab.engine import EngineError, World


def two_layers(checking=True):
    """Two rows of discs (overlapping slightly within each row), one above y = 0 and one below,
    split by a horizontal joint. The rows start 0.5 r apart, beyond the Verlet margin, and the
    top row moves down: contacts across the joint form only after the joint exists."""
    r = 1e-3
    xs = np.arange(10) * 1.99 * r
    top = np.column_stack([xs, np.full(10, 1.25 * r)])
    pos = np.vstack([top, np.column_stack([xs, np.full(10, -r)])])
    w = World(pos, np.full(20, r), local_damping=0.0)
    w.define_law("rock", "linear", kn=1e7, ks=5e6, fric=0.5)
    w.define_law("joint", "smooth_joint", sj_kn=1e10, sj_ks=5e9, sj_fric=0.3)
    w.set_default_law("rock")
    w.joint_side_checking = checking
    j = w.add_joint(np.array([[-0.01, 0.0], [0.03, 0.0]]), "joint")
    v = np.zeros((20, 2))
    v[:10, 1] = -0.1
    w.set_velocities(v)
    w.fix(list(range(20)))  # prescribed motion: the rows move as rigid lines
    return w, j


def close(w):
    """Cycle until the rows touch across the joint."""
    for _ in range(200):
        w.cycle(20)
        c = w.contacts()
        if np.any((c["a"] < 10) != (c["b"] < 10)):
            return c
    raise AssertionError("the rows never met")


def test_sides_and_law_assignment():
    w, j = two_layers()
    assert j == 0 and w.joint_side_checking
    sides = w.joint_sides
    # Side 2 (bit set) is left of the polyline's direction: above a left-to-right profile.
    assert np.all(sides[:10] & 1) and not np.any(sides[10:] & 1)
    c = close(w)
    across = (c["a"] < 10) != (c["b"] < 10)
    assert across.any() and (~across).any()
    joint_law = 1  # the second law defined
    assert np.all(c["law"][across] == joint_law)
    assert np.all(c["law"][~across] == 0)


def test_checking_off_uses_the_group_table():
    w, _ = two_layers(checking=False)
    assert not w.joint_side_checking
    c = close(w)
    across = (c["a"] < 10) != (c["b"] < 10)
    # Without joint-side checking a contact that forms across the joint gets the group
    # table's law, as a plain "cut" model would: the rock law.
    assert np.all(c["law"][across] == 0)


@pytest.mark.parametrize(
    ("poly", "match"),
    [
        ([[0.0, 0.0]], "at least 2"),
        ([[0.0, 0.0], [0.0, 0.0]], "zero length"),
        ([[0.0, 0.0], [np.nan, 1.0]], "finite"),
        ([[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]], "intersect"),
    ],
)
def test_bad_polylines(poly, match):
    w, _ = two_layers()
    with pytest.raises(EngineError, match=match):
        w.add_joint(np.array(poly, dtype=float).reshape(-1, 2), "joint")


def test_joint_law_must_exist():
    w, _ = two_layers()
    with pytest.raises(EngineError, match="nolaw"):
        w.add_joint(np.array([[0.0, 0.0], [1.0, 0.0]]), "nolaw")
