"""Engine support for the specimen genesis: cycle_until, contact_counts,
equilibrium_ratio and the local damping / density scaling setters, seen from Python."""

import numpy as np
import pytest

from conftest import lattice_world
from jointlab.engine import EngineError
from jointlab.specimen import stress as st


def squeezed(threads=1):
    # Grown radii in a fixed box with the wall at rest: the packing must settle, not flow.
    w = lattice_world(10, 10, seed=4, threads=threads, density_scaling=True)
    w.set_wall_velocity(2, (0.0, 0.0))
    w.set_velocities(np.zeros((len(w), 2)))
    w.set_radii(w.radii * 1.2)
    return w


def test_cycle_until_matches_the_numpy_ratio():
    w = squeezed()
    steps, q = w.cycle_until(100_000, 1e-3, check=100, min_steps=200)
    assert q < 1e-3 and 200 <= steps < 100_000 and steps % 100 == 0
    assert w.equilibrium_ratio() == q
    assert q == pytest.approx(st.unbalanced_ratio(w), rel=1e-9)
    w2 = squeezed(threads=2)
    assert w2.cycle_until(100_000, 1e-3, check=100, min_steps=200) == (steps, q)
    assert w2.state_checksum() == w.state_checksum()


def test_contact_counts_match_the_contact_dicts():
    w = squeezed()
    w.cycle(500)
    pp, pw = w.contact_counts()
    assert pp.dtype == np.uint32 and len(pp) == len(pw) == len(w)
    ref_pp, ref_pw = st.contact_counts(w)
    np.testing.assert_array_equal(pp, ref_pp)
    np.testing.assert_array_equal(pw, ref_pw)
    assert pw.sum() > 0


def test_setters_and_bad_input():
    w = lattice_world(4, 4)
    w.cycle(5)
    dt = w.dt
    # dt = 1 under density scaling: the wall and the discs must be at rest.
    w.set_wall_velocity(2, (0.0, 0.0))
    w.set_velocities(np.zeros((len(w), 2)))
    w.set_density_scaling(True)
    w.cycle(5)
    assert w.dt == 1.0
    w.set_density_scaling(False)
    w.cycle(5)
    assert w.dt == pytest.approx(dt, rel=0.5)
    w.set_local_damping(0.0)
    for bad in (1.0, -0.1, float("nan")):
        with pytest.raises(EngineError, match="local_damping"):
            w.set_local_damping(bad)
    with pytest.raises(EngineError, match="ratio"):
        w.cycle_until(100, 0.0)
    with pytest.raises(EngineError):
        w.cycle_until(100, 1e-3, check=0)


def test_set_positions_moves_discs_and_names_bad_input():
    w = squeezed()
    x = w.positions.copy()
    x[0] += (1e-5, -2e-5)
    w.set_positions(x)
    np.testing.assert_array_equal(w.positions, x)
    w.cycle(1)  # the candidate lists follow the move
    with pytest.raises(EngineError, match="positions"):
        w.set_positions(x[:-1])
    x[2, 1] = np.nan
    with pytest.raises(EngineError, match="positions"):
        w.set_positions(x)
