"""Small engine worlds for the results tests (a module, not conftest.py: tests/engine has
a conftest of its own and a shared name would be ambiguous to import)."""

import math

import numpy as np

from jointlab.engine import World


def box_world(n: int = 4, seed: int = 0) -> World:
    """n * n discs (radii 0.9-1 mm) on a 2 mm lattice in a four-wall box whose top wall moves
    down: small, deterministic on one thread, with contacts after a few hundred steps."""
    rng = np.random.default_rng(seed)
    j, i = np.divmod(np.arange(n * n), n)
    pos = np.column_stack([(i + 0.5) * 2e-3, (j + 0.5) * 2e-3])
    w = World(pos, rng.uniform(0.9e-3, 1.0e-3, n * n), 2650.0, threads=1)
    w.define_law("rock", "linear", kn=1e7, ks=5e6, fric=0.5)
    w.define_law("platen", "linear", kn=1e7, ks=0.0)
    w.set_default_law("rock")
    s = n * 2e-3
    w.add_wall((-s, 0.0), (2 * s, 0.0), "platen")
    w.add_wall((s, -s), (s, 2 * s), "platen")
    w.add_wall((-s, s), (2 * s, s), "platen", velocity=(0.0, -0.05))
    w.add_wall((0.0, -s), (0.0, 2 * s), "platen")
    w.set_velocities(rng.uniform(-0.02, 0.02, (n * n, 2)))
    return w


def broken_pair() -> World:
    """Two bonded discs pulled apart until the bond breaks in tension: one crack."""
    r = 0.01
    w = World(np.array([[0.0, 0.0], [2 * r, 0.0]]), np.array([r, r]), timestep=1e-6)
    w.define_law(
        "rock", "linear_pbond", kn=1e6, ks=1e6, fric=0.5, pb_emod=1e9, pb_kratio=2.0,
        pb_ten=1e5, pb_coh=1e5, pb_fa=math.radians(30),
    )  # fmt: skip
    w.set_default_law("rock")
    w.fix([0, 1])
    w.set_velocities(np.array([[0.0, 0.0], [1e-3, 0.0]]))
    w.install_bonds("rock")
    w.cycle(2100)
    assert len(w.cracks()["time"]) == 1
    return w


def squeezed_world() -> World:
    w = box_world()
    w.cycle(1500)
    assert len(w.contacts()["a"]) > 0
    return w
