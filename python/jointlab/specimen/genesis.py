"""Bonded-particle specimen genesis (Potyondy & Cundall 2004, with a friction-controlled
porosity after Chareyre et al. 2002). The procedure, its parameters and its sources are in
docs/specimen.md; the engine does every time step, Python only steers between settles.

The same steps make shear box genesis (the improved shear box genesis study): with a
:class:`Divider` the two blocks on either side of it are placed with their own radius ranges and
pressed against it as a temporary wall, which the test world no longer has.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import numpy as np

import jointlab.specimen.packing as pk
import jointlab.specimen.stress as st
from jointlab.engine import World
from jointlab.errors import JointlabError
from jointlab.specimen.config import MaterialConfig, PackingConfig
from jointlab.specimen.divider import BLOCKS, Divider

# Steps between two looks at the equilibrium ratio (inside the engine, World.cycle_until): a
# settle takes 500-20000 steps, so stopping within 250 of equilibrium costs little.
BLOCK = 250
# Each expansion stage grows radii by at most 10%: touching discs then overlap by at most
# 0.2 r, well inside the engine's 0.5 r guard.
STAGE_GROWTH = 1.1
# Friction reduction: mu <- 0.8 mu per round, and 0 below this (a smaller one cannot matter).
FRICTION_FACTOR = 0.8
MIN_FRICTION = 2e-3
# Without a locked-in stress to aim at, the friction reduction stops once the packing is just
# jammed: a mean stress of 1e-5 E (overlaps ~1e-5 r, negligible for the porosity).
JAMMED_STRAIN = 1e-5
# Radius changes per stress-installation step stay below 0.2%: a loose packing then jams
# gently instead of being squeezed (0.2% of radius is ~0.003 of porosity).
MAX_SCALE_STEP = 0.002
# The rock laws of the blocks, in group order: "rock" for the lower block (and the whole of a
# specimen of one material), "rock_upper" for an upper block of its own material.
ROCK_LAWS = ("rock", "rock_upper")
# Shear box genesis: a floater grows to at most this many times its block's largest radius.
FLOATER_MAX_RANGE = 1.2
# Seating after shear box genesis: the top wall's servo moves at most this many mean disc
# diameters per second (as the shear test's consolidation).
SEAT_VMAX_DIAMETERS = 50.0
# New contacts of a grown floater overlap by this fraction of its radius, so they carry force.
FLOATER_OVERLAP = 1e-4

# The default floater elimination ("auto") seats floaters from the first round, with learned
# stress steps, in a single packing whose locked-in strain sigma0 / E is below this: there
# growth cannot meet the floater target (granite at 0.1 MPa, 1.6e-6: 0.28-0.66% floaters left
# after four rounds) and only pays for the seating that follows it (350k steps at 3k discs
# against 74k seating from the start); every example and calibrated specimen has 4e-5 to 1e-4
# and keeps growth, bit for bit.
SEAT_FIRST_STRAIN = 1e-5

# Learned stress steps (``stress_steering = "learned"``): aim at this fraction of the gap,
# dividing the affine step by the last measured response, by at most STEER_MAX_GAIN.
STEER_CLOSE = 0.85
STEER_MAX_GAIN = 1.25

Progress = Callable[[str, dict], None]
# Called on the test world before it first settles (so before any bond goes in), or after
# the bonds are in (the world then settles again).
Hook = Callable[[World], None]


@dataclass
class Specimen:
    """A bonded specimen ready for a lab test.

    ``world`` holds the discs, the laws ``"rock"`` (linear_pbond, the default for every pair)
    and ``"platen"`` (linear, on every wall), the walls and the installed bonds. Stresses are
    in Pa, compression positive. ``divider``: the temporary wall of shear box genesis, if any
    (groups are then the blocks, 0 below it and 1 above).
    """

    world: World
    shape: str
    width: float
    height: float
    diameter: float | None
    area: float
    walls: dict[str, int | list[int]]
    groups: dict[int, str]
    porosity: float
    particles: int
    bonds: int
    floating_fraction: float
    isotropic_stress_pa: float
    stress_tensor_pa: np.ndarray
    seed: int
    seconds: float
    genesis_friction: float
    genesis_steps: int
    r_min: float
    r_max: float
    packing: PackingConfig
    material: MaterialConfig
    log: list[tuple[str, dict]] = field(default_factory=list)
    divider: Divider | None = None
    # The floater elimination and stress steering the genesis used ("auto" resolved).
    floater_method: str = ""
    # Shear box genesis with blocks of their own materials: (lower, upper).
    block_materials: tuple[MaterialConfig, MaterialConfig] | None = None

    def summary(self) -> dict:
        """Plain numbers for summary.json and benchmarks."""
        return dict(
            shape=self.shape,
            particles=self.particles,
            porosity=self.porosity,
            bonds=self.bonds,
            floating_fraction=self.floating_fraction,
            isotropic_stress_pa=self.isotropic_stress_pa,
            seed=self.seed,
            seconds=self.seconds,
            genesis_friction=self.genesis_friction,
            genesis_steps=self.genesis_steps,
            floater_method=self.floater_method,
        )


class PorosityMissed(JointlabError):
    """The genesis ended off the porosity target (the default's seat-first attempt starts
    again with growth when it gets this); ``earlier`` is what the attempt spent."""

    def __init__(self, message: str, earlier: _Earlier):
        super().__init__(message)
        self.earlier = earlier


@dataclass
class _Earlier:
    """What a given-up attempt left: its log and its steps (they count in genesis_steps)."""

    log: list[tuple[str, dict]]
    steps: int


class _Steer:
    """Cycling helpers shared by the genesis world and the final world."""

    def __init__(
        self,
        world: World,
        area: float,
        cfg: PackingConfig,
        report: Progress,
        blocks: np.ndarray | None = None,
        block_areas: np.ndarray | None = None,
    ):
        self.w, self.area, self.cfg, self.report = world, area, cfg, report
        # While a divider separates the blocks (shear box genesis) each is a container of its
        # own: its stress is installed by its own radius scale (both blocks fill their area
        # with the same solid fraction, but the thinner one, or the one with larger discs
        # relative to its size, has more wall-loosened packing and jams at a higher porosity:
        # one scale for both would jam one and leave the other loose), and its floaters grow
        # towards its own discs only.
        self.blocks, self.block_areas = blocks, block_areas
        # Walls whose contacts do not count for floaters: the divider's (temporary).
        self.temporary: list[int] = []
        # Largest radius a floater may grow to (None: no limit), per disc.
        self.r_cap: np.ndarray | None = None
        # Floaters grow towards both blocks' discs (pk.floater_radii's ``across``).
        self.across = False
        self.steps = 0
        # Floater seating ("seat", or the fallback of "grow_then_seat"): the container's walls
        # as lines, and the overlap of a seated floater's contacts as a fraction of its radius.
        self.walls: tuple[np.ndarray, np.ndarray] | None = None
        self.seat_strain = FLOATER_OVERLAP

    def settle(self, tol: float, max_steps: int, min_steps: int = 2 * BLOCK) -> float:
        """Cycle in blocks until the equilibrium ratio is below ``tol`` (or max_steps).

        The engine looks at the ratio every BLOCK steps itself (``World.cycle_until``, the
        same ratio as :func:`stress.unbalanced_ratio`), so a settle is one call however long
        it takes; max_steps is rounded up to whole blocks, as the looks fall on them."""
        limit = -(-max(max_steps, 1) // BLOCK) * BLOCK
        done, q = self.w.cycle_until(limit, tol, check=BLOCK, min_steps=min_steps)
        self.steps += done
        return q

    def stresses(self) -> np.ndarray:
        """Mean stress of the container, or of each block."""
        if self.blocks is None:
            return np.array([st.mean_stress(self.w, self.area)])
        return st.block_mean_stress(self.w, self.block_areas, self.blocks)

    def slopes(self, emod: float | np.ndarray) -> np.ndarray:
        if self.blocks is None:
            return np.array([st.contact_stiffness_sum(self.w, self.area, emod)])
        return st.block_stiffness_sum(self.w, self.block_areas, self.blocks, emod)

    def scale_radii(self, factor: float | np.ndarray) -> None:
        self.w.set_radii(self.w.radii * factor)
        self.w.set_velocities(np.zeros((len(self.w), 2)))

    def porosity(self) -> float:
        r = self.w.radii
        return 1.0 - float(np.sum(np.pi * r * r)) / self.area

    def block_porosity(self) -> np.ndarray:
        r = self.w.radii
        solid = np.bincount(self.blocks, np.pi * r * r, minlength=len(self.block_areas))
        return 1.0 - solid / self.block_areas

    def install_stress(
        self, target: float, tol: float, emod: float | np.ndarray, max_steps: int
    ) -> None:
        """Scale every radius by one factor (one per block) until the mean stress (of each
        block) is within tol of target.

        Each step is e = (target - sigma) / S with S the stiffness of the current contacts if
        no disc moved (:func:`stress.contact_stiffness_sum`). Rearrangement makes the real
        response softer than S, so the steps undershoot and the stress approaches the target
        from one side: it never overshoots into unjamming, which would let the packing
        collapse and lose its porosity (a secant iteration did exactly that).

        ``stress_steering = "learned"``: each step after the first is divided by the response
        the last one met (measured change / S e, ~0.7 in a frictionless packing near jamming:
        the non-affine relaxation), aiming at STEER_CLOSE of the gap, by at most
        STEER_MAX_GAIN: the real response would have to be 1 / STEER_CLOSE times stiffer than
        the last one's before a step overshoots, and a block whose step overshoots goes back to
        the affine steps.
        """
        learned = self.cfg.stress_steering == "learned"
        sig = self.stresses()
        gain = np.ones(len(sig))
        frozen = np.zeros(len(sig), dtype=bool)
        for _ in range(60):
            done = np.abs(sig - target) <= tol * target
            if np.all(done):
                break
            slope = self.slopes(emod)
            e = np.full(len(sig), MAX_SCALE_STEP)
            stiff = slope > 0
            e[stiff] = gain[stiff] * (target - sig[stiff]) / slope[stiff]
            e = np.where(done, 0.0, np.clip(e, -MAX_SCALE_STEP, MAX_SCALE_STEP))
            self.scale_radii(1.0 + (float(e[0]) if self.blocks is None else e[self.blocks]))
            self.settle(self.cfg.equilibrium_ratio, max_steps)
            old, sig = sig, self.stresses()
            if learned:
                # Overshot (crossed the target by more than tol): affine steps from here on.
                frozen |= (np.sign(target - sig) != np.sign(target - old)) & ~(
                    np.abs(sig - target) <= tol * target
                )
                pred = slope * e
                k = np.ones(len(sig))
                k[pred != 0] = (sig - old)[pred != 0] / pred[pred != 0]
                learnt = np.clip(STEER_CLOSE / np.clip(k, 1e-3, 1.0), 1.0, STEER_MAX_GAIN)
                gain = np.where(frozen, 1.0, np.where(pred != 0, learnt, gain))
            info = dict(stress_pa=self.mean(sig), target_pa=target, porosity=self.porosity())
            if self.blocks is not None:
                info["block_stress_pa"] = sig.tolist()
                info["block_porosity"] = self.block_porosity().tolist()
            self.report("stress", info | dict(steps=self.steps))

    def mean(self, sig: np.ndarray) -> float:
        """The container's mean stress from the blocks' (Love's sums add up)."""
        if self.blocks is None:
            return float(sig[0])
        return float(np.sum(sig * self.block_areas) / self.area)


def build_specimen(
    packing: PackingConfig,
    material: MaterialConfig,
    *,
    threads: int = 1,
    progress: Progress | None = None,
    bonded: bool = True,
    divider: Divider | None = None,
    before_bonds: Hook | None = None,
    after_bonds: Hook | None = None,
    block_materials: tuple[MaterialConfig, MaterialConfig] | None = None,
    floaters_across: bool = False,
    seat: bool = False,
) -> Specimen:
    """Generate a bonded specimen (see docs/specimen.md for the steps and their sources).

    ``divider`` (shear box genesis, a rectangle without regions): the discs are placed in the
    two blocks it separates, each with its own radius range, and every genesis step runs with
    it as a frictionless wall, up to the bonds; then it goes and the blocks come to rest on
    each other. ``before_bonds`` is called on the test world before it first settles (shear
    box genesis adds its joint there, so no bond crosses it), ``after_bonds`` once the bonds
    are in (the cut method cuts its joint there); after either the divider's removal or
    ``after_bonds`` the world settles again.

    ``block_materials`` (with a divider): the lower and the upper block's own materials (the
    improved shear box genesis study's Table 2). The lower block's rock is the law ``"rock"``, the
    upper block's ``"rock_upper"`` (assigned to the pairs inside it); the platens stay
    ``material``'s.

    Opt-in shear box genesis changes (``[joint] floaters_across_divider`` and
    ``seat_after_release``, docs/specimen.md; off, the specimen is the one made before them):
    ``floaters_across`` (with a divider): the divider's contacts do not count for floaters, a
    growing floater counts the other block's discs and grows to at most FLOATER_MAX_RANGE times
    its block's r_max; ``seat``: the top wall's servo seats the upper block under the locked-in
    stress once the divider has gone.

    The default ``floater_elimination = "auto"``: in a single packing of stiff rock at a small
    locked-in stress (sigma0 / E below SEAT_FIRST_STRAIN) floaters are seated from the first
    round with learned stress steps (``"seat"``, ``stress_steering = "learned"``, the same
    specimen bit for bit), and where that misses the porosity target (a box of less than ~3k
    discs stays near its jamming porosity) the genesis starts again as ``"grow_then_seat"``;
    everywhere else it is ``"grow_then_seat"``, bit for bit (the tests and examples all are).
    ``"grow_then_seat"``: a single packing (no divider) whose bonded specimen the growth left
    with more floaters than ``floating_max_fraction`` has its floaters seated in the genesis
    world and its test world made again; a specimen that met the target by growth is the one
    ``"grow"`` makes, bit for bit. ``before_bonds`` is called on every test world made, the
    ones given up too.

    Raises :class:`JointlabError` when the porosity target cannot be reached at the requested
    locked-in stress (the message gives the porosity reached and what to change). The result
    is bitwise the same for the same configs whatever ``threads`` is.
    """
    t0 = time.perf_counter()
    kw = dict(
        threads=threads,
        progress=progress,
        bonded=bonded,
        divider=divider,
        before_bonds=before_bonds,
        after_bonds=after_bonds,
        block_materials=block_materials,
        floaters_across=floaters_across,
        seat=seat,
    )
    earlier = None
    *tries, last = _attempts(packing, material, divider)
    for cfg in tries:
        try:
            return replace(_build(cfg, material, t0=t0, **kw), packing=packing)
        except PorosityMissed as e:
            earlier = e.earlier
            info = dict(reason=str(e), steps=earlier.steps)
            earlier.log.append(("seat_first_given_up", info))
            if progress is not None:
                progress("seat_first_given_up", info)
    return replace(_build(last, material, t0=t0, earlier=earlier, **kw), packing=packing)


def _attempts(
    packing: PackingConfig, material: MaterialConfig, divider: Divider | None
) -> list[PackingConfig]:
    """The genesis configs to try in order, "auto" resolved (see build_specimen): seating from
    the start with learned stress steps, then growth with the seating fallback, for a single
    packing of stiff rock at a small locked-in stress; else the one method asked."""
    steering = packing.stress_steering
    own = packing.floater_elimination
    out = []
    if own == "auto":
        own = "grow_then_seat"
        stiff = packing.isotropic_stress / material.emod < SEAT_FIRST_STRAIN
        if divider is None and packing.isotropic_stress > 0 and stiff:
            learned = "learned" if steering == "auto" else steering
            out.append(
                packing.model_copy(update=dict(floater_elimination="seat", stress_steering=learned))
            )
    plain = "affine" if steering == "auto" else steering
    out.append(packing.model_copy(update=dict(floater_elimination=own, stress_steering=plain)))
    return out


def _build(
    packing: PackingConfig,
    material: MaterialConfig,
    *,
    t0: float,
    threads: int,
    progress: Progress | None,
    bonded: bool,
    divider: Divider | None,
    before_bonds: Hook | None,
    after_bonds: Hook | None,
    block_materials: tuple[MaterialConfig, MaterialConfig] | None,
    floaters_across: bool,
    seat: bool,
    earlier: _Earlier | None = None,
) -> Specimen:
    """build_specimen with "auto" resolved: ``packing`` names its floater elimination and
    stress steering. ``earlier``: a given-up attempt, whose log and steps this one carries
    on. Raises PorosityMissed off the porosity target, before any hook but ``before_bonds``."""
    cfg = packing
    if divider is not None and cfg.floater_elimination == "seat":
        # Seating looks for holes among the discs and the container's walls, not the divider:
        # refused rather than quietly grown in place.
        raise JointlabError(
            'specimen.floater_elimination: "seat" is for single packings; shear box genesis '
            'grows its floaters ("grow", or the default, which grows only there; or [joint] '
            "floaters_across_divider)"
        )
    log: list[tuple[str, dict]] = [] if earlier is None else earlier.log

    def report(stage: str, info: dict) -> None:
        log.append((stage, info))
        if progress is not None:
            progress(stage, info)

    width, height = cfg.size
    if divider is None:
        bl = pk.bands(cfg)
        areas = pk.band_areas(cfg, bl)
    else:
        bl = pk.blocks(cfg, divider)
        areas = divider.block_areas(width, height)
    rng = np.random.default_rng(cfg.seed)
    radii, groups = pk.radii_and_groups(cfg, rng, bl, areas)
    pos = pk.place(cfg, radii, groups, rng, bl, divider)
    # Spatial order before the World exists: the engine streams over its arrays.
    order = pk.morton_order(pos, width, height)
    pos, radii, groups = pos[order], radii[order], groups[order]
    area = pk.container_area(cfg)
    segments = pk.container_walls(cfg)
    n = len(radii)
    report("placed", dict(particles=n))

    # Genesis world: density scaling (dt = 1, every disc equally fast to settle; genesis is
    # not a dynamic process) and local damping 0.7.
    gw = World(
        pos, radii * pk.START_SCALE, cfg.density, groups, density_scaling=True, threads=threads
    )
    mu = cfg.genesis_friction
    if block_materials is not None and divider is None:
        raise JointlabError("block_materials: blocks of their own materials need a divider")
    mats = (material,) if block_materials is None else tuple(block_materials)
    # The genesis law of each block (the upper block's, if it has its own material, is
    # assigned to its pairs after the walls' law, as the test world's rock below).
    genesis_laws = ["genesis"] + [f"genesis_{b}" for b in BLOCKS[1 : len(mats)]]

    def genesis_law(friction: float) -> None:
        for name, m in zip(genesis_laws, mats, strict=True):
            gw.define_law(name, "linear", emod=m.emod, kratio=m.kratio, fric=friction)

    genesis_law(mu)
    wall_law = material.platen_params() | {"fric": 0.0}
    gw.define_law("genesis_wall", "linear", **wall_law)
    gw.set_default_law("genesis")
    for k, name in enumerate(genesis_laws[1:], start=1):
        gw.assign_law(k, k, name)
    # The stress installation's contact stiffness: one modulus, or each block's.
    emod = material.emod if block_materials is None else np.array([m.emod for m in mats])
    temporary = [] if divider is None else divider.segments()
    for p0, p1 in segments + temporary:
        gw.add_wall(p0, p1, "genesis_wall")
    if divider is None:
        g = _Steer(gw, area, cfg, report)
    else:
        g = _Steer(gw, area, cfg, report, groups, areas)
        if floaters_across:
            g.across = True
            g.temporary = list(range(len(segments), len(segments) + len(temporary)))
            # Floaters along the divider grow towards their own block (its contacts do not
            # count), some round after round in its corners: no more than 20% past the block's
            # range.
            g.r_cap = FLOATER_MAX_RANGE * np.array([b.r_max for b in bl])[groups]
    g.walls = pk.wall_lines(segments)
    tol = cfg.equilibrium_ratio
    # Waves cross the packing in ~sqrt(N) disc diameters; allow generously more.
    max_steps = max(20_000, int(200 * math.sqrt(n)))

    # 1. Radius expansion in stages to the final radii (porosity on target from here on).
    s = pk.START_SCALE
    while s < 1.0:
        s = min(1.0, s * STAGE_GROWTH)
        gw.set_radii(radii * s)
        gw.set_velocities(np.zeros((n, 2)))
        # Intermediate stages only need their overlaps resolved, the last one equilibrium.
        last = s >= 1.0
        q = g.settle(tol if last else 10 * tol, max_steps if last else max_steps // 4)
        report("expansion", dict(scale=s, ratio=q, steps=g.steps))
    gw.set_radii(radii)

    # 2-4. At the current genesis friction: install the locked-in isotropic stress by a
    # uniform radius scale and eliminate floaters (alternately: growing floaters adds stress,
    # lowering the stress frees discs). The porosity this leaves falls as the friction falls
    # (a less frictional skeleton jams denser), so the friction is lowered step by step until
    # the porosity is on target (Chareyre et al. 2002's porosity control).
    target = cfg.isotropic_stress
    aim = target if target > 0 else JAMMED_STRAIN * material.emod
    tol_s = cfg.isotropic_stress_tolerance / 2
    # A seated floater's contacts overlap as much as the locked-in stress presses the others
    # (strain sigma0 / E: 1e-4 at 1 GPa and 0.1 MPa, FLOATER_OVERLAP).
    g.seat_strain = aim / float(np.max(emod))
    while True:
        _stress_and_floaters(g, aim, tol_s, emod, max_steps, cfg.floater_elimination == "seat")
        n_now = g.porosity()
        report("friction", dict(friction=mu, porosity=n_now, steps=g.steps))
        if n_now <= cfg.porosity + cfg.porosity_tolerance / 2 or mu == 0:
            break
        mu = mu * FRICTION_FACTOR if mu * FRICTION_FACTOR >= MIN_FRICTION else 0.0
        genesis_law(mu)
        g.settle(tol, max_steps)

    # 5. The test world: fresh contacts of the rock law (the material's friction) and platens.
    # Its normal forces equal the genesis ones (same deformability stiffness, absolute normal
    # force); the genesis shear forces (at most mu Fn, mu small by now) are not carried over,
    # so the world settles once more before the bonds go in.
    def test_world() -> tuple[World, _Steer, list[int], list[int], int]:
        fw = World(gw.positions, gw.radii, cfg.density, groups, threads=threads)
        fw.define_law("rock", "linear_pbond", **mats[0].rock_params())
        fw.define_law("platen", "linear", **material.platen_params())
        fw.set_default_law("rock")
        wall_ids = [fw.add_wall(p0, p1, "platen") for p0, p1 in segments]
        temporary_ids: list[int] = []
        if before_bonds is not None:
            before_bonds(fw)
        if divider is None:
            f = _Steer(fw, area, cfg, report)
        else:
            # The blocks stay apart until they are bonded (the improved shear box genesis study,
            # section 4, steps 1-4): an unbonded block let go of its wall relaxes by ~sigma0 / E,
            # which unjams a packing at sigma0 / E ~ 1e-4, and its boundary discs then wander into
            # the hollows of the other block's surface. The temporary wall comes after its own law,
            # so the laws and walls that stay are numbered as without it.
            fw.define_law("divider", "linear", **wall_law)
            temporary_ids = [fw.add_wall(p0, p1, "divider") for p0, p1 in temporary]
            # The upper block's own rock, if any, after every law the lab tests number.
            for k, m in enumerate(mats[1:], start=1):
                fw.define_law(ROCK_LAWS[k], "linear_pbond", **m.rock_params())
                fw.assign_law(k, k, ROCK_LAWS[k])
            f = _Steer(fw, area, cfg, report, groups, areas)
        f.settle(tol, max_steps)
        f.install_stress(aim, tol_s, emod, max_steps)
        gap = cfg.bond_gap_ratio * float(fw.radii.min())
        # bonded=False leaves an unbonded granular specimen of the same packing (a control:
        # it must have no tensile strength).
        bonds = sum(fw.install_bonds(ROCK_LAWS[k], gap) for k in range(len(mats))) if bonded else 0
        return fw, f, wall_ids, temporary_ids, bonds

    fw, f, wall_ids, temporary_ids, bonds = test_world()
    # 6. Fallback of the default ("grow_then_seat", single packings): a specimen the growth
    # left with too many floaters (stiff rock at a small locked-in stress, docs/specimen.md)
    # is given up; the genesis world, where the growth ended, seats its floaters in one round,
    # its stress is installed again, and the test world is made again from it, until the
    # specimen meets the target (at most floater_rounds times). The check is the final one
    # (bonded pairs count as contacts): the genesis world's own count, of touching contacts
    # only, kept 2-4 seated discs of 1500 flickering round after round at overlaps of
    # sigma0 / E ~ 1e-6 r, which the bond gap covers. A specimen that met the target by growth
    # is the one "grow" makes, bit for bit.
    spent = 0 if earlier is None else earlier.steps
    fallback = cfg.floater_elimination == "grow_then_seat" and divider is None
    for _ in range(cfg.floater_rounds if fallback else 0):
        left = _floating(fw, cfg)
        if left <= cfg.floating_max_fraction:
            break
        report("seating", dict(floating_fraction=left, steps=g.steps))
        floaters, pw = _floaters(g, cfg)
        if floaters.size == 0:
            break
        _floater_round(g, cfg, floaters, pw, True, max_steps)
        g.install_stress(aim, tol_s, emod, max_steps)
        spent += f.steps
        fw, f, wall_ids, temporary_ids, bonds = test_world()
    r_now = fw.radii
    # The porosity is final here (nothing below scales a radius): checked before the hooks.
    porosity = 1.0 - float(np.sum(np.pi * r_now * r_now)) / area
    if abs(porosity - cfg.porosity) > cfg.porosity_tolerance:
        side = "below" if porosity < cfg.porosity else "above"
        hint = (
            "a frictionless packing at this stress is no denser: ask for a higher porosity, "
            "a wider radius range, or more discs across (walls loosen the packing near them)"
            if side == "above"
            else "the packing jammed denser than asked: raise genesis_friction (a frictional "
            "genesis jams looser) or ask for a lower porosity"
        )
        raise PorosityMissed(
            f"porosity: reached {porosity:.4f}, {side} the target {cfg.porosity} by more than "
            f"porosity_tolerance = {cfg.porosity_tolerance} ({hint})",
            _Earlier(log, g.steps + spent + f.steps),
        )
    if divider is not None:
        # The wall goes; the blocks come to rest on each other through the contacts across
        # (smooth joints, if before_bonds added the joint), seated under the locked-in stress.
        fw.remove_walls(temporary_ids)
        if seat:
            _seat(f, wall_ids[2], width, aim, tol_s, tol, max_steps)
    if after_bonds is not None:
        after_bonds(fw)
    if divider is not None or after_bonds is not None:
        f.settle(tol, max_steps)
        report("released", dict(stress_pa=st.mean_stress(fw, area), steps=f.steps))
    fw.set_velocities(np.zeros((n, 2)))
    fw.set_angular_velocities(np.zeros(n))

    floating = _floating(fw, cfg)
    tensor = st.average_stress(fw, area)
    report("bonded", dict(bonds=bonds, porosity=porosity, floating_fraction=floating))
    if cfg.shape == "rectangle":
        names = ("bottom", "right", "top", "left")
        walls: dict[str, int | list[int]] = dict(zip(names, wall_ids, strict=True))
    else:
        walls = {"ring": wall_ids}
    return Specimen(
        world=fw,
        shape=cfg.shape,
        width=width,
        height=height,
        diameter=cfg.diameter,
        area=area,
        walls=walls,
        groups={i: b.name for i, b in enumerate(bl)},
        porosity=porosity,
        particles=n,
        bonds=bonds,
        floating_fraction=floating,
        isotropic_stress_pa=float(np.trace(tensor) / 2),
        stress_tensor_pa=tensor,
        seed=cfg.seed,
        seconds=time.perf_counter() - t0,
        genesis_friction=mu,
        genesis_steps=g.steps + spent + f.steps,
        r_min=float(r_now.min()),
        r_max=float(r_now.max()),
        packing=cfg,
        material=material,
        log=log,
        divider=divider,
        block_materials=block_materials,
        floater_method=f"{cfg.floater_elimination}, {cfg.stress_steering} stress steps",
    )


def _floating(world: World, cfg: PackingConfig) -> float:
    """Fraction of the discs with fewer than floating_min_contacts contacts (walls and bonded
    pairs count)."""
    pp, pw = st.contact_counts(world)
    return float(np.mean(pp + pw < cfg.floating_min_contacts))


def _floaters(g: _Steer, cfg: PackingConfig) -> tuple[np.ndarray, np.ndarray]:
    """The genesis world's floaters (fewer than floating_min_contacts touching contacts, walls
    count) and their wall contacts; reported as a "floaters" stage."""
    pp, pw = st.contact_counts(g.w, g.temporary)
    floaters = np.flatnonzero(pp + pw < cfg.floating_min_contacts)
    g.report(
        "floaters", dict(fraction=floaters.size / len(g.w), porosity=g.porosity(), steps=g.steps)
    )
    return floaters, pw[floaters]


def _floater_round(
    g: _Steer, cfg: PackingConfig, floaters: np.ndarray, pw: np.ndarray, seat: bool, max_steps: int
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
    new = pk.floater_radii(pos, r, floaters, need, FLOATER_OVERLAP, g.blocks, g.r_cap, g.across)
    w.set_radii(new)
    w.set_velocities(np.zeros((len(w), 2)))
    g.settle(cfg.equilibrium_ratio, max_steps)


def _eliminate_floaters(g: _Steer, cfg: PackingConfig, max_steps: int, seat: bool) -> int:
    """Floater rounds until the floating fraction is at most the target. Returns the number
    of rounds that grew discs (0: nothing to do)."""
    for rounds in range(30):
        floaters, pw = _floaters(g, cfg)
        if floaters.size / len(g.w) <= cfg.floating_max_fraction:
            return rounds
        _floater_round(g, cfg, floaters, pw, seat, max_steps)
    return rounds


def _stress_and_floaters(
    g: _Steer, aim: float, tol: float, emod: float | np.ndarray, max_steps: int, seat: bool
) -> None:
    """Install the locked-in stress and eliminate floaters, alternately (growing floaters adds
    stress, lowering the stress frees discs), until a stress installation leaves no floaters to
    eliminate (or ``floater_rounds`` times), the stress last. Each elimination jams the packing
    (at 1 GPa and 0.1 MPa: to 4, 1.6, 0.4, 0.17 MPa after the first four) and the next
    installation frees discs again, less each time; main's four alternations left 3% floaters
    in shear box genesis, 16 (opt-in) fewer. A packing that needs no more stops as early."""
    for _ in range(g.cfg.floater_rounds):
        g.install_stress(aim, tol, emod, max_steps)
        if _eliminate_floaters(g, g.cfg, max_steps, seat) == 0:
            break
    g.install_stress(aim, tol, emod, max_steps)


def _seat(
    g: _Steer, top: int, width: float, aim: float, tol: float, ratio: float, max_steps: int
) -> None:
    """Bring the upper block down onto the lower one under the locked-in stress: a servo on
    the top wall holds sigma_yy = aim until the world is in equilibrium, then goes, and the
    wall stays where it is.

    Two blocks made against one wall meet at a few points only once it goes, so the vertical
    locked-in stress relaxes into the gap between their surfaces (sigma_yy fell to ~1 kPa of
    0.1 MPa) and the discs that leaned on the top and bottom walls lose their contacts."""
    w = g.w
    d = 2.0 * float(np.mean(w.radii))
    servo = w.add_servo([top], (0.0, -1.0), aim, area=width, vmax=SEAT_VMAX_DIAMETERS * d)
    start = g.steps
    while g.steps - start < 4 * max_steps:
        q = g.settle(ratio, max_steps, min_steps=BLOCK)
        measured = w.servo(servo)["measured_stress"]
        if abs(measured - aim) <= tol * aim and q < ratio:
            break
    w.remove_servo(servo)
    w.set_wall_velocity(top, (0.0, 0.0))
    info = dict(stress_pa=measured, target_pa=aim, ratio=q, steps=g.steps)
    g.report("seated", info | dict(top_displacement_m=float(w.wall_displacements[top, 1])))
