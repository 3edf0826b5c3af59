"""Measurements the genesis steers by: average stress (Love), equilibrium ratio, contact counts.

All from the engine's contact arrays in numpy, once per block of cycles, never per step.
"""

from __future__ import annotations

import numpy as np


def average_stress(world, area: float) -> np.ndarray:
    """Average stress tensor of the assembly (Pa, compression positive), 2 x 2 symmetric.

    Love's formula (Potyondy & Cundall 2004, docs/engine.md "Measurements", with the porosity factor
    folded into the container area): sigma_ij = (1 / A) sum_c f_i l_j over the contacts c,
    f the force on body b and l the branch vector from body a's centre to b's (particle
    pairs), or from the contact point to the particle's centre (wall contacts). A compressive
    contact pushes b away from a, so f . l > 0: compression positive. Summing over the wall
    contacts too makes this the stress of the whole container, which in equilibrium equals
    the walls' reactions per length.
    """
    x = world.positions
    c = world.contacts()
    s = np.einsum("ci,cj->ij", c["force"], x[c["b"]] - x[c["a"]])
    cw = world.contacts(walls=True)
    s += np.einsum("ci,cj->ij", cw["force"], x[cw["b"]] - cw["point"])
    s /= area
    return 0.5 * (s + s.T)


def mean_stress(world, area: float) -> float:
    """(sigma_xx + sigma_yy) / 2 of :func:`average_stress` (Pa, compression positive)."""
    return float(np.trace(average_stress(world, area)) / 2)


def unbalanced_ratio(world) -> float:
    """Mean unbalanced force / mean contact normal force (PFC's "ratio average").

    0 in a perfect equilibrium, O(1) for discs in free flight or colliding. With no contact
    force at all the packing is loose and at rest only if nothing moves; that case returns 0
    when the discs are still, else infinity (the caller keeps cycling).
    """
    c = world.contacts()
    cw = world.contacts(walls=True)
    fn = np.concatenate([np.abs(c["normal_force"]), np.abs(cw["normal_force"])])
    f = world.forces
    unbalanced = float(np.mean(np.hypot(f[:, 0], f[:, 1])))
    mean_fn = float(np.mean(fn)) if fn.size else 0.0
    if mean_fn > 0:
        return unbalanced / mean_fn
    v = world.velocities
    return 0.0 if not np.any(v) else float("inf")


def contact_counts(world, ignore_walls=()) -> tuple[np.ndarray, np.ndarray]:
    """Per disc: (particle contacts, wall contacts) that touch now (or are bonded). Contacts
    with the walls in ``ignore_walls`` are not counted: shear box genesis leaves out its
    temporary divider, whose contacts go when it does."""
    n = len(world)
    c = world.contacts()
    cw = world.contacts(walls=True)
    pp = np.bincount(c["a"], minlength=n) + np.bincount(c["b"], minlength=n)
    kept = ~np.isin(cw["a"], np.asarray(ignore_walls, dtype=np.int64))
    pw = np.bincount(cw["b"][kept], minlength=n)
    return pp.astype(np.int64), pw.astype(np.int64)


def contact_stiffness_sum(world, area: float, emod: float) -> float:
    """d(mean stress) / d(radius scale) if no disc moved (Pa per unit relative radius change).

    Scaling every radius by (1 + e) raises each overlap by (r_a + r_b) e, so each normal force
    by kn (r_a + r_b) e, kn = 2 min(r) E / (r_a + r_b) (deformability method); the mean of
    Love's stress then rises by (1 / 2A) sum kn (r_a + r_b) d e. Rearrangement makes the real
    response softer, so the genesis only uses this for its first step and then secants.
    """
    x = world.positions
    r = world.radii
    c = world.contacts()
    a, b = c["a"], c["b"]
    d = np.hypot(*(x[b] - x[a]).T)
    kn = 2 * np.minimum(r[a], r[b]) * emod
    return float(np.sum(kn * d) / (2 * area))


def block_mean_stress(world, areas: np.ndarray, blocks: np.ndarray) -> np.ndarray:
    """Mean stress (sigma_xx + sigma_yy) / 2 of each block (Pa, compression positive), the
    discs of block k being those with ``blocks == k`` and ``areas[k]`` its area.

    Love's formula per block, in its per-particle form: a contact adds f . (x_c - x_p) to the
    block of each particle p it touches (x_c the contact point; the trace of f_i l_j is f . l,
    so the symmetrisation does not matter). A pair inside one block adds f . (x_b - x_a), as
    :func:`average_stress` does, and the blocks' stresses weighted by their areas sum to it.
    """
    x = world.positions
    c = world.contacts()
    cw = world.contacts(walls=True)
    a, b, f, p = c["a"], c["b"], c["force"], c["point"]
    # Compression positive: minus (contact point - centre) . (force on the particle), the
    # force on b being f and on a -f.
    on_a = np.sum(f * (p - x[a]), axis=1)
    on_b = np.sum(f * (x[b] - p), axis=1)
    wall = np.sum(cw["force"] * (x[cw["b"]] - cw["point"]), axis=1)
    k = len(areas)
    s = (
        np.bincount(blocks[a], on_a, minlength=k)
        + np.bincount(blocks[b], on_b, minlength=k)
        + np.bincount(blocks[cw["b"]], wall, minlength=k)
    )
    return s / (2 * np.asarray(areas))


def block_stiffness_sum(world, areas: np.ndarray, blocks: np.ndarray, emod) -> np.ndarray:
    """:func:`contact_stiffness_sum` of each block, radii scaled block by block (pairs across
    two blocks are left out: they would respond to both blocks' scales). ``emod``: one
    modulus, or one per block (blocks of their own materials)."""
    x = world.positions
    r = world.radii
    c = world.contacts()
    a, b = c["a"], c["b"]
    inside = blocks[a] == blocks[b]
    a, b = a[inside], b[inside]
    d = np.hypot(*(x[b] - x[a]).T)
    e = np.broadcast_to(np.asarray(emod, dtype=float), (len(areas),))[blocks[a]]
    kn = 2 * np.minimum(r[a], r[b]) * e
    return np.bincount(blocks[a], kn * d, minlength=len(areas)) / (2 * np.asarray(areas))
