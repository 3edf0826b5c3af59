"""The engine seen from Python: arrays in and out, physics sanity, determinism, checkpoints,
pickling, the GIL, and clear errors for bad input."""

import pickle
import threading

import numpy as np
import pytest

from conftest import lattice_world
from jointlab.engine import LAW_KINDS, CheckpointError, EngineError, UnstableError, World


def test_arrays_round_trip(small_world):
    w = small_world
    assert len(w) == 100 and w.num_walls == 4
    assert w.positions.shape == (100, 2) and w.velocities.shape == (100, 2)
    assert w.radii.shape == (100,) and w.groups.dtype == np.uint32
    m = w.masses
    np.testing.assert_allclose(m, 2650.0 * np.pi * w.radii**2)  # t = 1 m discs
    w.cycle(500)
    # The automatic step is re-evaluated at each neighbour-list rebuild, so t is a sum of steps.
    assert w.step == 500 and 400 * w.dt < w.time < 600 * w.dt
    c = w.contacts()
    n = len(c["a"])
    assert n == w.active_contacts[0] > 0
    assert c["force"].shape == (n, 2) and c["point"].shape == (n, 2)
    assert np.all(c["normal_force"] > 0)  # compression positive, linear law has no tension
    # The contact point lies between the two centres.
    pa, pb = w.positions[c["a"]], w.positions[c["b"]]
    along = np.einsum("ij,ij->i", c["point"] - pa, pb - pa) / np.einsum(
        "ij,ij->i", pb - pa, pb - pa
    )
    assert np.all((along > 0) & (along < 1))
    assert w.wall_forces.shape == (4, 2) and w.wall_segments.shape == (4, 2, 2)
    assert "linear" in LAW_KINDS


def test_free_flight_is_exact():
    # No contacts, no damping: a disc moves in a straight line at constant velocity, and under
    # gravity the central-difference scheme reproduces the parabola at the step points
    # (x = v t + g t^2 / 2 exactly, up to rounding, for constant force).
    w = World(
        np.array([[0.0, 0.0]]),
        np.array([1e-3]),
        local_damping=0.0,
        gravity=(0.0, -9.81),
        timestep=1e-4,
    )
    w.define_law("l", "linear", kn=1e6)
    w.set_default_law("l")
    w.set_velocities(np.array([[1.0, 2.0]]))
    w.cycle(1000)
    t = 0.1
    x, y = w.positions[0]
    assert x == pytest.approx(1.0 * t, rel=1e-12)
    # Leapfrog starting from v(-dt/2) = v0 is offset by g dt t / 2 from the exact parabola.
    assert y == pytest.approx(2.0 * t - 0.5 * 9.81 * t * t - 0.5 * 9.81 * 1e-4 * t, rel=1e-9)


def test_one_and_two_threads_bitwise_identical():
    a = lattice_world(60, 60, seed=3, threads=1)
    b = lattice_world(60, 60, seed=3, threads=2)
    a.cycle(300)
    b.cycle(300)
    assert a.state_checksum() == b.state_checksum()
    np.testing.assert_array_equal(a.positions, b.positions)
    np.testing.assert_array_equal(a.wall_forces, b.wall_forces)


def test_checkpoint_restore_continue(tmp_path):
    straight = lattice_world(20, 20, seed=5)
    straight.cycle(700)
    first = lattice_world(20, 20, seed=5)
    first.cycle(300)
    path = tmp_path / "run.ckpt"
    first.save(path)
    assert not list(tmp_path.glob("*.tmp")), "atomic write leaves no temporary file"
    resumed = World.load(path)
    resumed.cycle(400)
    assert resumed.state_checksum() == straight.state_checksum()
    assert resumed.energy() == straight.energy()


def test_pickle_round_trip(small_world):
    small_world.cycle(100)
    clone = pickle.loads(pickle.dumps(small_world))
    small_world.cycle(100)
    clone.cycle(100)
    assert clone.state_checksum() == small_world.state_checksum()


def test_cycle_releases_the_gil():
    w = lattice_world(40, 40)
    ticks = 0
    done = threading.Event()

    def run():
        w.cycle(20_000)
        done.set()

    t = threading.Thread(target=run)
    t.start()
    while not done.is_set():
        ticks += 1
        done.wait(0.001)
    t.join()
    # If cycle held the GIL the main thread could not have looped while it ran.
    assert ticks > 5


def test_energy_keys(small_world):
    small_world.cycle(200)
    e = small_world.energy()
    assert set(e) == {
        "kinetic",
        "strain",
        "friction",
        "damping",
        "dashpot",
        "boundary",
        "body",
        "bond_break",
        "supplied",
        "balance",
    }
    assert e["damping"] > 0


def test_servo_from_python():
    w = lattice_world(15, 15)
    w.set_wall_velocity(2, (0.0, 0.0))
    s = w.add_servo([2], (0.0, -1.0), 5e4, area=0.03, vmax=0.05)
    w.cycle(20_000)
    st = w.servo(s)
    assert st["target_stress"] == 5e4
    assert st["measured_stress"] == pytest.approx(5e4, rel=0.01)


def test_bad_inputs_raise_clear_errors():
    pos = np.zeros((2, 2))
    with pytest.raises(EngineError, match=r"radii\[1\]"):
        World(pos, np.array([1.0, -1.0]))
    with pytest.raises(EngineError, match=r"radii\[0\]"):
        World(pos, np.array([0.0, 1.0]))
    with pytest.raises(EngineError, match=r"positions\[1\]\.y"):
        World(np.array([[0.0, 0.0], [1.0, np.nan]]), np.ones(2))
    with pytest.raises(EngineError, match=r"density\[0\]"):  # zero mass
        World(pos, np.ones(2), density=0.0)
    with pytest.raises(EngineError, match=r"radii has 3 entries, expected 2"):
        World(pos, np.ones(3))
    with pytest.raises(EngineError, match=r"shape \(N, 2\)"):
        World(np.zeros((2, 3)), np.ones(2))
    with pytest.raises(EngineError, match="density"):
        World(pos, np.ones(2), density=np.ones(5))
    w = World(np.array([[0.0, 0.0], [3.0, 0.0]]), np.ones(2))
    with pytest.raises(EngineError, match="unknown contact law kind 'hertzian'|\"hertzian\""):
        w.define_law("x", "hertzian", kn=1.0)
    with pytest.raises(EngineError, match="kk"):
        w.define_law("x", "linear", kk=1.0)
    with pytest.raises(EngineError, match=r"linear\.kn"):
        w.define_law("x", "linear", kn=-5.0)
    with pytest.raises(EngineError, match="must be a number"):
        w.define_law("x", "linear", kn="stiff")
    w.define_law("l", "linear", kn=1e6)
    with pytest.raises(EngineError, match="non-zero length"):
        w.add_wall((0.0, 0.0), (0.0, 0.0), "l")
    with pytest.raises(EngineError, match="nolaw"):
        w.add_wall((0.0, 0.0), (1.0, 0.0), "nolaw")
    with pytest.raises(EngineError, match="no law for contacts between groups 0 and 0"):
        w.cycle(1)
    with pytest.raises(EngineError, match="threads"):
        w.threads = 0
    with pytest.raises(EngineError, match=r"velocities\[0\]"):
        w.set_velocities(np.array([[np.inf, 0.0], [0.0, 0.0]]))
    with pytest.raises(EngineError, match="particle index 7"):
        w.fix([7])
    with pytest.raises(CheckpointError):
        World.load("/nonexistent/run.ckpt")
    with pytest.raises(CheckpointError, match="bad magic"):
        World.from_bytes(b"garbage bytes here")


def test_blow_up_guard_raises_unstable():
    w = World(np.array([[0.0, 1.1e-3]]), np.array([1e-3]), local_damping=0.0, timestep=1e-4)
    w.define_law("soft", "linear", kn=1.0)
    w.set_default_law("soft")
    w.add_wall((-1.0, 0.0), (1.0, 0.0), "soft")
    w.set_velocities(np.array([[0.0, -1.0]]))
    with pytest.raises(UnstableError, match="Likely cause"):
        w.cycle(1000)
