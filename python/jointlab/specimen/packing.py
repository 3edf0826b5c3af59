"""Pure numpy pieces of the genesis: disc counts and radii per band, non-overlapping random
placement, the spatial (Morton) order, the container's walls, and floater growth. With a
divider (shear box genesis) the two blocks on either side of it take the place of the bands.

Randomness comes only from the ``numpy.random.Generator`` passed in (PCG64 from
``default_rng(seed)``), consumed in a fixed order, so a seed gives the same discs on every
platform and numpy version that keeps PCG64's stream (numpy guarantees it for PCG64).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np

from jointlab.errors import JointlabError
from jointlab.specimen.config import PackingConfig
from jointlab.specimen.divider import BLOCKS, Divider

# Discs are first placed at this fraction of their final radii, without overlaps: at a solid
# fraction of ~0.2 random sequential placement always finds room quickly (it jams at ~0.55).
START_SCALE = 0.5
MAX_TRIES = 10_000
# New contacts of a grown or seated floater overlap by this fraction of its radius, so they
# carry force.
FLOATER_OVERLAP = 1e-4


@dataclass(frozen=True)
class Band:
    """A horizontal band of the container with its radius range; group = its index. A block of
    shear box genesis is the part of its band on one side of the divider (side -1: below,
    +1: above; 0: an ordinary band)."""

    name: str
    y_min: float
    y_max: float
    r_min: float
    r_max: float
    side: int = 0


def bands(cfg: PackingConfig) -> list[Band]:
    """The configured regions plus the base range for any height they leave uncovered."""
    _, top = cfg.size
    regions = sorted(cfg.regions, key=lambda r: r.y_min)
    out: list[Band] = []
    y = 0.0
    for r in regions:
        if r.y_min > y:
            out.append(Band("base", y, r.y_min, cfg.r_min, cfg.r_max))
        out.append(Band(r.name, r.y_min, r.y_max, r.r_min, r.r_max))
        y = r.y_max
    if y < top:
        out.append(Band("base", y, top, cfg.r_min, cfg.r_max))
    return out


def blocks(cfg: PackingConfig, divider: Divider) -> list[Band]:
    """The lower and upper block of shear box genesis, as bands spanning the heights their
    discs can reach (the placement keeps each disc on its side of the divider)."""
    _, h = cfg.size
    y = divider.polyline[:, 1]
    (a0, b0), (a1, b1) = divider.ranges
    return [
        Band(BLOCKS[0], 0.0, float(y.max()), a0, b0, side=-1),
        Band(BLOCKS[1], float(y.min()), h, a1, b1, side=1),
    ]


def polygon_segments(diameter: float, r_min: float) -> int:
    """Number of walls of the regular polygon around a disc specimen.

    The polygon circumscribes the circle (its edges are tangent to it), so it bulges out by
    R (1 / cos(pi / M) - 1) at the corners; M is chosen to keep that below 5% of r_min, so the
    outline is round on the scale of the smallest disc. The walls join end to end, so no disc
    can escape between them whatever M is.
    """
    R = diameter / 2
    m = math.pi / math.acos(1.0 / (1.0 + 0.05 * r_min / R))
    return max(24, math.ceil(m))


def container_walls(cfg: PackingConfig) -> list[tuple[tuple[float, float], tuple[float, float]]]:
    """Wall segments (p0, p1): bottom, right, top, left for a rectangle (counter-clockwise,
    so the inside is on each segment's left); the polygon's edges for a disc."""
    if cfg.shape == "rectangle":
        w, h = cfg.size
        return [
            ((0.0, 0.0), (w, 0.0)),
            ((w, 0.0), (w, h)),
            ((w, h), (0.0, h)),
            ((0.0, h), (0.0, 0.0)),
        ]
    R = cfg.diameter / 2
    m = polygon_segments(cfg.diameter, min(b.r_min for b in bands(cfg)))
    rv = R / math.cos(math.pi / m)
    ang = 2 * math.pi * (np.arange(m + 1) + 0.5) / m
    v = [(R + rv * math.cos(a), R + rv * math.sin(a)) for a in ang]
    return [(v[i], v[i + 1]) for i in range(m)]


def container_area(cfg: PackingConfig) -> float:
    """Area inside the walls (m^2, t = 1): the rectangle, or the disc's polygon."""
    if cfg.shape == "rectangle":
        w, h = cfg.size
        return w * h
    m = polygon_segments(cfg.diameter, min(b.r_min for b in bands(cfg)))
    R = cfg.diameter / 2
    return m * R * R * math.tan(math.pi / m)


def _band_area(cfg: PackingConfig, b: Band) -> float:
    if cfg.shape == "rectangle":
        return cfg.size[0] * (b.y_max - b.y_min)
    # Circle of radius R centred at height R: integral of the chord length over the band.
    # (The polygon adds a sliver of ~1e-3 of the area near the walls; porosity uses the
    # polygon's area, and the band counts scale to it below.)
    R = cfg.diameter / 2

    def below(y: float) -> float:
        u = min(max((y - R) / R, -1.0), 1.0)
        return R * R * (u * math.sqrt(1 - u * u) + math.asin(u) + math.pi / 2)

    return below(b.y_max) - below(b.y_min)


def band_areas(cfg: PackingConfig, band_list: list[Band]) -> np.ndarray:
    """Area of each band, scaled so that they sum to the container's area."""
    areas = np.array([_band_area(cfg, b) for b in band_list])
    return areas * (container_area(cfg) / areas.sum())


def disc_count(area: float, porosity: float, r_min: float, r_max: float) -> int:
    """Discs of radius uniform in [r_min, r_max] that fill ``area`` (m^2) to ``porosity``:
    round(A (1 - n) / (pi E[r^2])), E[r^2] = (a^2 + ab + b^2) / 3."""
    mean_area = math.pi * (r_min**2 + r_min * r_max + r_max**2) / 3
    return int(round(area * (1.0 - porosity) / mean_area))


def estimated_discs(
    cfg: PackingConfig, ranges: dict[str, tuple[float, float, float]] | None = None
) -> int:
    """The specimen's disc count before any genesis, from its area, porosity and radius ranges
    (what :func:`radii_and_groups` will draw, to rounding). ``ranges``: shear box genesis's
    blocks as {name: (area, r_min, r_max)} in place of the bands."""
    if ranges is not None:
        return sum(disc_count(a, cfg.porosity, lo, hi) for a, lo, hi in ranges.values())
    band_list = bands(cfg)
    areas = band_areas(cfg, band_list)
    return sum(
        disc_count(a, cfg.porosity, b.r_min, b.r_max) for b, a in zip(band_list, areas, strict=True)
    )


def radii_and_groups(
    cfg: PackingConfig,
    rng: np.random.Generator,
    band_list: list[Band] | None = None,
    areas: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Final radii (uniform in each band's range) and band index of every disc. ``band_list``
    and ``areas`` default to the config's bands; shear box genesis passes its blocks.

    Each band gets N_b = round(A_b (1 - n) / (pi E[r^2])) discs, E[r^2] = (a^2 + ab + b^2) / 3
    for r uniform in [a, b]; the sampled radii are then scaled by one factor per band so that
    their area is exactly A_b (1 - n). The factor is 1 +- O(1 / sqrt(N_b)), so the radii stay
    in their range up to that, and the porosity is on target before any rearrangement.
    """
    band_list = bands(cfg) if band_list is None else band_list
    areas = band_areas(cfg, band_list) if areas is None else areas
    solid = 1.0 - cfg.porosity
    radii, groups = [], []
    for g, (b, a) in enumerate(zip(band_list, areas, strict=True)):
        n = disc_count(a, cfg.porosity, b.r_min, b.r_max)
        if n < 1:
            raise JointlabError(
                f"region {b.name!r} ({b.y_min} to {b.y_max} m) is too thin for one disc of "
                f"radius {b.r_min} to {b.r_max} m"
            )
        r = rng.uniform(b.r_min, b.r_max, n)
        r *= math.sqrt(a * solid / float(np.sum(np.pi * r * r)))
        radii.append(r)
        groups.append(np.full(n, g, dtype=np.int64))
    return np.concatenate(radii), np.concatenate(groups)


def place(
    cfg: PackingConfig,
    radii: np.ndarray,
    groups: np.ndarray,
    rng: np.random.Generator,
    band_list: list[Band] | None = None,
    divider: Divider | None = None,
) -> np.ndarray:
    """Random centres, discs at START_SCALE of their radii not overlapping each other or the
    walls; each disc's centre lies in its own band. Largest discs first (they are the hardest
    to fit). A block's discs also lie on their side of the divider, clear of it. Returns (N, 2)
    positions in the input order."""
    band_list = bands(cfg) if band_list is None else band_list
    s = START_SCALE
    rs = radii * s
    cell = 2.0 * float(rs.max())
    grid: dict[tuple[int, int], list[int]] = {}
    pos = np.zeros((len(radii), 2))
    R = cfg.diameter / 2 if cfg.shape == "disc" else 0.0
    w, h = cfg.size
    for i in np.argsort(-radii, kind="stable"):
        ri = float(rs[i])
        b = band_list[int(groups[i])]
        y_lo, y_hi = max(b.y_min, ri), min(b.y_max, h - ri)
        for _ in range(MAX_TRIES):
            x = float(rng.uniform(ri, w - ri))
            y = float(rng.uniform(y_lo, y_hi))
            if cfg.shape == "disc" and math.hypot(x - R, y - R) > R - ri:
                continue
            if b.side and not _clear_of(divider, b.side, x, y, ri):
                continue
            cx, cy = int(x // cell), int(y // cell)
            if _free(grid, pos, rs, x, y, ri, cx, cy):
                break
        else:
            raise JointlabError(
                f"could not place disc {i} (r = {radii[i]} m) in region {b.name!r} after "
                f"{MAX_TRIES} tries: porosity {cfg.porosity} is too low for this geometry"
            )
        pos[i] = (x, y)
        grid.setdefault((cx, cy), []).append(int(i))
    return pos


def _clear_of(divider: Divider, side: int, x: float, y: float, r: float) -> bool:
    """Whether a disc at (x, y) of radius r lies on `side` of the divider without touching it."""
    if (y > float(divider.y_at(x))) != (side > 0):
        return False
    return divider.distance(x, y, r) >= r


def _free(grid, pos, rs, x, y, ri, cx, cy) -> bool:
    for ix in (cx - 1, cx, cx + 1):
        for iy in (cy - 1, cy, cy + 1):
            for j in grid.get((ix, iy), ()):
                dx, dy = x - pos[j, 0], y - pos[j, 1]
                rr = ri + rs[j]
                if dx * dx + dy * dy < rr * rr:
                    return False
    return True


def morton_order(pos: np.ndarray, width: float, height: float) -> np.ndarray:
    """Permutation sorting discs along a Z-order (Morton) curve of their centres, so that
    neighbours in space are near in memory (the engine's force and gather passes stream over
    the arrays). 16 bits per axis: cells of size/65536, far below a disc."""
    q = np.clip(pos / np.array([width, height]) * 65535.0, 0, 65535).astype(np.uint64)
    code = _spread(q[:, 0]) | (_spread(q[:, 1]) << np.uint64(1))
    return np.argsort(code, kind="stable")


def _spread(v: np.ndarray) -> np.ndarray:
    v = v & np.uint64(0xFFFF)
    for shift, mask in ((8, 0x00FF00FF), (4, 0x0F0F0F0F), (2, 0x33333333), (1, 0x55555555)):
        v = (v | (v << np.uint64(shift))) & np.uint64(mask)
    return v


class _CellIndex:
    """Discs binned in square cells of side ``cell`` (at least the largest search distance),
    for the discs in the 3 x 3 cells around one of them."""

    def __init__(self, pos: np.ndarray, cell: float):
        self.key = np.floor(pos / cell).astype(np.int64)
        self.ny = int(self.key[:, 1].max()) + 3
        flat = (self.key[:, 0] + 1) * self.ny + self.key[:, 1] + 1
        self.order = np.argsort(flat, kind="stable")
        self.sorted_keys = flat[self.order]

    def around(self, i: int) -> np.ndarray:
        """The other discs in the 3 x 3 cells around disc ``i``, column by column."""
        cand = []
        for dx in (-1, 0, 1):
            base = (self.key[i, 0] + 1 + dx) * self.ny + self.key[i, 1] + 1
            lo = np.searchsorted(self.sorted_keys, base - 1, "left")
            hi = np.searchsorted(self.sorted_keys, base + 1, "right")
            cand.append(self.order[lo:hi])
        j = np.concatenate(cand)
        return j[j != i]


def floater_radii(
    pos: np.ndarray,
    radii: np.ndarray,
    floaters: np.ndarray,
    need: np.ndarray,
    overlap: float,
    blocks: np.ndarray | None = None,
    r_cap: np.ndarray | None = None,
    across: bool = False,
) -> np.ndarray:
    """New radii for the floaters: each grows until it reaches its k-th nearest neighbour's
    surface, k = its missing contacts + its current ones, plus ``overlap`` (a fraction of its
    radius) so the new contacts carry force. Growth is capped at 20% per call: a floater in a
    large void then needs several rounds, and no overlap ever exceeds the engine's guard.
    With ``blocks`` (shear box genesis) only neighbours of the same block count, unless
    ``across`` (``[joint] floaters_across_divider``, opt-in): then the other block's discs count
    too, neighbouring floaters each close half the gap between them, and no growth overlaps a
    neighbour by more than 0.2 of the smaller radius (halved between two floaters). The divider
    has no thickness, so a disc across it is as near as it looks (discs pair through walls in the
    engine) and becomes a contact once the divider goes; counting only its own block, a
    floater on the divider grew through it into the other block's discs (up to 0.54 of the
    smaller radius with 0.4 mm discs below 1.2 mm ones). ``r_cap`` (per disc): no floater
    grows past it (a disc in a corner of the divider would otherwise grow round after round,
    to 1.6 times its block's largest radius)."""
    out = radii.copy()
    if floaters.size == 0:
        return out
    cell = 2.2 * float(radii.max())
    cells = _CellIndex(pos, cell)
    is_floater = np.zeros(len(radii), dtype=bool)
    is_floater[floaters] = True
    for i, k in zip(floaters, need, strict=True):
        j = cells.around(i)
        if blocks is not None and not across:
            j = j[blocks[j] == blocks[i]]
        if j.size == 0:
            continue
        gap = np.hypot(*(pos[j] - pos[i]).T) - radii[j] - radii[i]
        kk = min(int(k), gap.size) - 1
        if not across:
            # Main's growth (the default): to the k-th neighbour, at most 20% of the radius.
            g = np.partition(gap, kk)[kk]
            grow = max(g, 0.0) + overlap * radii[i]
            out[i] = radii[i] + min(grow, 0.2 * radii[i])
            if r_cap is not None:
                out[i] = max(radii[i], min(out[i], r_cap[i]))
            continue
        nearest = np.argsort(gap, kind="stable")
        g = gap[nearest[kk]]
        # A neighbour that grows in the same round closes the gap from its side too: each of
        # the two closes half of it (floaters side by side, as along shear box genesis' divider,
        # would otherwise overlap by twice the growth).
        if is_floater[j[nearest[kk]]]:
            g = 0.5 * g
        grow = max(g, 0.0) + overlap * radii[i]
        # Every neighbour nearer than the k-th is overlapped by the growth too, and by its own
        # growth if it is a floater: at most 0.2 of the smaller radius between any two (blocks
        # of their own sizes put discs of 2.5 times the radius side by side).
        near = j[gap < grow]
        cap = 0.2 * radii[i]
        if near.size:
            cap = min(cap, 0.2 * float(radii[near].min()))
        if np.any(is_floater[near]):
            cap *= 0.5
        out[i] = radii[i] + min(grow, cap)
        if r_cap is not None:
            out[i] = max(radii[i], min(out[i], r_cap[i]))
    return out


# Floater caging: the nearest candidates (discs and walls) whose triplets are tried, and the
# farthest a caged floater's centre may move (a fraction of its radius: it stays in its hole).
CAGE_CANDIDATES = 7
CAGE_MAX_SHIFT = 0.5


def wall_lines(segments) -> tuple[np.ndarray, np.ndarray]:
    """Points and inward unit normals of the container's wall segments (counter-clockwise,
    the inside on each segment's left). The container is convex, so the half-planes of its
    walls intersect exactly in it."""
    p0 = np.array([s[0] for s in segments], dtype=float)
    d = np.array([s[1] for s in segments], dtype=float) - p0
    n = np.stack([-d[:, 1], d[:, 0]], axis=1)
    return p0, n / np.hypot(n[:, 0], n[:, 1])[:, None]


def cage_floaters(
    pos: np.ndarray,
    radii: np.ndarray,
    floaters: np.ndarray,
    overlap: float,
    walls: tuple[np.ndarray, np.ndarray],
    grow: float = 0.2,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Seat each floater in the hole of its neighbours: the disc tangent to three of them
    (discs or walls; the problem of Apollonius), overlapping each by ``overlap`` (a fraction of
    its radius), no larger than (1 + grow) times and no smaller than the floater, its centre
    within CAGE_MAX_SHIFT radii of where it was, overlapping no other neighbour by more, and
    held by its three contacts (their directions span the plane: no half-plane holds them).

    Growing a floater in place until it reaches its third neighbour (:func:`floater_radii`)
    overlaps the nearer two by the difference of the gaps, up to 0.2 r: at a locked-in
    stress of 1e-6 E that is 1e4 times the overlap of the other contacts, and the packing
    jams (the mean stress rose from 0.1 MPa to 1-25 MPa at 62 GPa); a seated floater carries
    its share instead. The floaters are seated one after the other (index order), each against
    the others' new places. Returns the new positions, radii, and which floaters were seated
    (no triplet satisfied the conditions for the others: the caller grows them in place)."""
    pos, out = pos.copy(), radii.copy()
    seated = np.zeros(floaters.size, dtype=bool)
    if floaters.size == 0:
        return pos, out, seated
    q, nrm = walls
    # A seated disc (at most (1 + grow) r_max, moved by at most CAGE_MAX_SHIFT r) reaches
    # neighbours whose centres lie within (2 + grow + CAGE_MAX_SHIFT) r_max: one cell around.
    cell = (2.0 + grow + CAGE_MAX_SHIFT) * float(radii.max()) * 1.05
    cells = _CellIndex(pos, cell)
    # Triplets of the nearest candidates, nearest first (by the sum of their ranks).
    trip = np.array(sorted(itertools.combinations(range(CAGE_CANDIDATES), 3), key=sum))
    for m, i in enumerate(floaters):
        j = cells.around(i)
        r0, x0 = float(out[i]), pos[i]
        # Candidates as circles (centre, radius) and walls as lines (point, normal): the
        # distance from a centre p to a candidate's surface is |p - c| - r or n . (p - q).
        dgap = np.hypot(*(pos[j] - x0).T) - out[j] - r0
        wgap = np.sum((x0 - q) * nrm, axis=1) - r0
        near_w = np.flatnonzero(wgap < cell)
        gaps = np.concatenate([dgap, wgap[near_w]])
        k = min(CAGE_CANDIDATES, gaps.size)
        if k < 3:
            continue
        pick = np.argsort(gaps, kind="stable")[:k]
        is_wall = pick >= j.size
        # Per candidate: centre or wall point, radius (0 for walls), wall normal.
        c, rc, nw = np.zeros((k, 2)), np.zeros(k), np.zeros((k, 2))
        c[~is_wall] = pos[j[pick[~is_wall]]]
        rc[~is_wall] = out[j[pick[~is_wall]]]
        c[is_wall] = q[near_w[pick[is_wall] - j.size]]
        nw[is_wall] = nrm[near_w[pick[is_wall] - j.size]]
        t = trip[np.all(trip < k, axis=1)]
        with np.errstate(all="ignore"):  # a diverging triplet ends non-finite: rejected
            z = _apollonius(c[t], rc[t], nw[t], is_wall[t], x0, r0, overlap * r0)
        if z is None:
            continue
        p, R, ok = z
        ok &= (R >= r0) & (R <= (1 + grow) * r0)
        ok &= np.hypot(*(p - x0).T) <= CAGE_MAX_SHIFT * r0
        if not np.any(ok):
            continue
        p, R = p[ok], R[ok]
        # No other neighbour overlapped by more than the seated contacts; of the holes that
        # are left, the largest (the floater fills it, as growing in place would).
        dd = np.hypot(*(pos[j][None] - p[:, None]).T).T - out[j][None] - R[:, None]
        dw = np.sum((p[:, None] - q[None]) * nrm[None], axis=2) - R[:, None]
        clear = (dd.min(axis=1) >= -1.5 * overlap * r0) & (dw.min(axis=1) >= -1.5 * overlap * r0)
        if not np.any(clear):
            continue
        best = np.flatnonzero(clear)[np.argmax(R[clear])]
        pos[i], out[i], seated[m] = p[best], float(R[best]), True
    return pos, out, seated


def _apollonius(c, rc, nw, is_wall, x0, r0, delta):
    """Newton's method for the discs (p, R) tangent to each triplet of candidates with an
    overlap delta: |p - c| - rc - R = -delta (discs), n . (p - c) - R = -delta (walls).
    Shapes (T, 3, ...). Returns (p, R, converged and held by its three contacts), or None."""
    T = c.shape[0]
    p = np.broadcast_to(x0, (T, 2)).copy()
    R = np.full(T, r0)
    for _ in range(12):
        v = p[:, None, :] - c
        dist = np.hypot(v[..., 0], v[..., 1])
        g = np.where(is_wall[..., None], nw, v / np.where(dist > 0, dist, 1.0)[..., None])
        d = np.where(is_wall, np.sum(nw * v, axis=2), dist - rc)
        F = d - R[:, None] + delta
        J = np.concatenate([g, -np.ones((T, 3, 1))], axis=2)
        det = np.linalg.det(J)
        good = np.abs(det) > 1e-12
        if not np.any(good):
            return None
        step = np.zeros((T, 3))
        step[good] = np.linalg.solve(J[good], F[good][..., None])[..., 0]
        p -= step[:, :2]
        R -= step[:, 2]
        if np.all(np.abs(step[good]) < 1e-13 * r0):
            break
    v = p[:, None, :] - c
    dist = np.hypot(v[..., 0], v[..., 1])
    d = np.where(is_wall, np.sum(nw * v, axis=2), dist - rc)
    conv = good & np.all(np.abs(d - R[:, None] + delta) < 1e-9 * r0, axis=1)
    # Directions from the centre to the three contacts; held when no half-plane holds them
    # all (the cross products of consecutive ones around the triangle share their sign).
    u = np.where(is_wall[..., None], -nw, -v)
    cr = [u[:, a, 0] * u[:, b, 1] - u[:, a, 1] * u[:, b, 0] for a, b in ((0, 1), (1, 2), (2, 0))]
    held = ((cr[0] > 0) & (cr[1] > 0) & (cr[2] > 0)) | ((cr[0] < 0) & (cr[1] < 0) & (cr[2] < 0))
    return p, R, conv & held
