"""Floaters: discs with fewer than ``floating_min_contacts`` contacts, which carry no load and
would be loose grains of the bonded rock. They are grown to touch their neighbours, or seated in
their holes, round after round, alternately with the stress installation (docs/specimen.md)."""

from __future__ import annotations

import numpy as np

import jointlab.specimen.packing as pk
import jointlab.specimen.stress as st
from jointlab.engine import World
from jointlab.specimen.config import PackingConfig
from jointlab.specimen.steering import Steer


def floating_fraction(world: World, cfg: PackingConfig) -> float:
    """Fraction of the discs with fewer than floating_min_contacts contacts (walls and bonded
    pairs count)."""
    pp, pw = st.contact_counts(world)
    return float(np.mean(pp + pw < cfg.floating_min_contacts))


def find_floaters(g: Steer, cfg: PackingConfig) -> tuple[np.ndarray, np.ndarray]:
    """The genesis world's floaters (fewer than floating_min_contacts touching contacts, walls
    count) and their wall contacts; reported as a "floaters" stage."""
    pp, pw = st.contact_counts(g.w, g.temporary)
    floaters = np.flatnonzero(pp + pw < cfg.floating_min_contacts)
    g.report(
        "floaters", dict(fraction=floaters.size / len(g.w), porosity=g.porosity(), steps=g.steps)
    )
    return floaters, pw[floaters]


def floater_round(
    g: Steer, cfg: PackingConfig, floaters: np.ndarray, pw: np.ndarray, seat: bool, max_steps: int
) -> None:
    """Grow the floaters to reach their nearest neighbours (``seat``: seat them in their holes,
    grow the rest), then settle."""
    w = g.w
    need = np.maximum(cfg.floating_min_contacts - pw, 1)
    pos = w.positions
    if seat:
        # Seat what can be seated in its hole (overlaps of the locked-in strain), grow the
        # rest in place.
        pos, r, seated = pk.cage_floaters(pos, w.radii, floaters, g.seat_strain, g.walls)
        floaters, need = floaters[~seated], need[~seated]
        w.set_positions(pos)
    else:
        r = w.radii
    new = pk.floater_radii(pos, r, floaters, need, pk.FLOATER_OVERLAP, g.blocks, g.r_cap, g.across)
    w.set_radii(new)
    w.set_velocities(np.zeros((len(w), 2)))
    g.settle(cfg.equilibrium_ratio, max_steps)


def eliminate_floaters(g: Steer, cfg: PackingConfig, max_steps: int, seat: bool) -> int:
    """Floater rounds until the floating fraction is at most the target. Returns the number
    of rounds that grew discs (0: nothing to do)."""
    for rounds in range(30):
        floaters, pw = find_floaters(g, cfg)
        if floaters.size / len(g.w) <= cfg.floating_max_fraction:
            return rounds
        floater_round(g, cfg, floaters, pw, seat, max_steps)
    return rounds


def stress_and_floaters(
    g: Steer, aim: float, tol: float, emod: float | np.ndarray, max_steps: int, seat: bool
) -> None:
    """Install the locked-in stress and eliminate floaters, alternately (growing floaters adds
    stress, lowering the stress frees discs), until a stress installation leaves no floaters to
    eliminate (or ``floater_rounds`` times), the stress last. Each elimination jams the packing
    (at 1 GPa and 0.1 MPa: to 4, 1.6, 0.4, 0.17 MPa after the first four) and the next
    installation frees discs again, less each time; main's four alternations left 3% floaters
    in shear box genesis, 16 (opt-in) fewer. A packing that needs no more stops as early."""
    for _ in range(g.cfg.floater_rounds):
        g.install_stress(aim, tol, emod, max_steps)
        if eliminate_floaters(g, g.cfg, max_steps, seat) == 0:
            break
    g.install_stress(aim, tol, emod, max_steps)
