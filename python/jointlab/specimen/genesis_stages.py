"""The stages of one genesis attempt, in their order (docs/specimen.md, "Procedure"): place the
discs, make the genesis world, grow the radii, install the locked-in stress and eliminate
floaters while the genesis friction falls, make and bond the test world, seat the floaters the
growth left (the default's fallback), check the porosity, then release the divider and run the
hooks. :class:`Attempt` carries what the stages share; :mod:`jointlab.specimen.genesis` runs
them and makes the specimen.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

import jointlab.specimen.packing as pk
import jointlab.specimen.stress as st
from jointlab.engine import World
from jointlab.errors import JointlabError
from jointlab.laws import LinearLaw
from jointlab.specimen.config import MaterialConfig, PackingConfig
from jointlab.specimen.divider import BLOCKS, Divider
from jointlab.specimen.floaters import (
    find_floaters,
    floater_round,
    floating_fraction,
    stress_and_floaters,
)
from jointlab.specimen.steering import BLOCK, Progress, Steer

# Each expansion stage grows radii by at most 10%: touching discs then overlap by at most
# 0.2 r, well inside the engine's 0.5 r guard.
STAGE_GROWTH = 1.1
# Friction reduction: mu <- 0.8 mu per round, and 0 below this (a smaller one cannot matter).
FRICTION_FACTOR = 0.8
MIN_FRICTION = 2e-3
# Without a locked-in stress to aim at, the friction reduction stops once the packing is just
# jammed: a mean stress of 1e-5 E (overlaps ~1e-5 r, negligible for the porosity).
JAMMED_STRAIN = 1e-5
# The rock laws of the blocks, in group order: "rock" for the lower block (and the whole of a
# specimen of one material), "rock_upper" for an upper block of its own material.
ROCK_LAWS = ("rock", "rock_upper")
# Seating after shear box genesis: the top wall's servo moves at most this many mean disc
# diameters per second (as the shear test's consolidation).
SEAT_VMAX_DIAMETERS = 50.0

# Called on the test world before it first settles (so before any bond goes in), or after
# the bonds are in (the world then settles again).
Hook = Callable[[World], None]


@dataclass(frozen=True)
class Options:
    """build_specimen's keyword arguments: the same for every attempt."""

    threads: int = 1
    progress: Progress | None = None
    bonded: bool = True
    divider: Divider | None = None
    before_bonds: Hook | None = None
    after_bonds: Hook | None = None
    block_materials: tuple[MaterialConfig, MaterialConfig] | None = None
    floaters_across: bool = False
    seat: bool = False


@dataclass
class Earlier:
    """What a given-up attempt left: its log and its steps (they count in genesis_steps)."""

    log: list[tuple[str, dict]]
    steps: int


class PorosityMissed(JointlabError):
    """The genesis ended off the porosity target (the default's seat-first attempt starts
    again with growth when it gets this); ``earlier`` is what the attempt spent."""

    def __init__(self, message: str, earlier: Earlier):
        super().__init__(message)
        self.earlier = earlier


@dataclass
class Placed:
    """The discs as placed (spatially ordered) and the container: ``bands`` are the radius
    bands (or the two blocks of shear box genesis) with their ``areas``; ``temporary`` the
    divider's wall segments."""

    width: float
    height: float
    bands: list[pk.Band]
    areas: np.ndarray
    positions: np.ndarray
    radii: np.ndarray
    groups: np.ndarray
    area: float
    segments: list
    temporary: list

    @property
    def n(self) -> int:
        return len(self.radii)


@dataclass
class GenesisWorld:
    """The genesis world and its steering: ``mats`` the blocks' materials, ``laws`` their
    genesis laws, ``emod`` the stress installation's contact stiffness (one modulus, or each
    block's), ``friction`` the genesis friction reached; ``aim`` and ``stress_tol`` the
    locked-in stress and its tolerance, once the stress stage has set them."""

    world: World
    steer: Steer
    mats: tuple[MaterialConfig, ...]
    laws: list[str]
    emod: float | np.ndarray
    wall_law: LinearLaw
    friction: float
    tol: float
    max_steps: int
    aim: float = 0.0
    stress_tol: float = 0.0

    def set_friction(self, friction: float) -> None:
        for name, m in zip(self.laws, self.mats, strict=True):
            LinearLaw(emod=m.emod, kratio=m.kratio, fric=friction).define(self.world, name)


@dataclass
class TestWorld:
    """The world the lab test gets, its steering, its walls (``temporary``: the divider's)
    and the bonds installed."""

    world: World
    steer: Steer
    wall_ids: list[int]
    temporary: list[int]
    bonds: int


@dataclass
class Attempt:
    """One genesis attempt: its configs and options, its log (carried on from a given-up
    attempt), then what each stage makes."""

    cfg: PackingConfig
    material: MaterialConfig
    opts: Options
    log: list[tuple[str, dict]] = field(default_factory=list)
    placed: Placed | None = None
    gen: GenesisWorld | None = None

    def report(self, stage: str, info: dict) -> None:
        self.log.append((stage, info))
        if self.opts.progress is not None:
            self.opts.progress(stage, info)


def check_divider(cfg: PackingConfig, divider: Divider | None) -> None:
    if divider is not None and cfg.floater_elimination == "seat":
        # Seating looks for holes among the discs and the container's walls, not the divider:
        # refused rather than quietly grown in place.
        raise JointlabError(
            'specimen.floater_elimination: "seat" is for single packings; shear box genesis '
            'grows its floaters ("grow", or the default, which grows only there; or [joint] '
            "floaters_across_divider)"
        )


def place_discs(att: Attempt) -> Placed:
    """Draw the radii (per band, or per block of shear box genesis) and place the discs at
    pk.START_SCALE of them, then sort them in space."""
    cfg, divider = att.cfg, att.opts.divider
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
    placed = Placed(
        width=width,
        height=height,
        bands=bl,
        areas=areas,
        positions=pos,
        radii=radii,
        groups=groups,
        area=pk.container_area(cfg),
        segments=pk.container_walls(cfg),
        temporary=[] if divider is None else divider.segments(),
    )
    att.report("placed", dict(particles=placed.n))
    return placed


def make_genesis_world(att: Attempt) -> GenesisWorld:
    """The genesis world: density scaling (dt = 1, every disc equally fast to settle; genesis
    is not a dynamic process), local damping 0.7, the genesis laws at genesis_friction and
    frictionless walls (the divider's too)."""
    cfg, material, opts, p = att.cfg, att.material, att.opts, att.placed
    gw = World(
        p.positions,
        p.radii * pk.START_SCALE,
        cfg.density,
        p.groups,
        density_scaling=True,
        threads=opts.threads,
    )
    if opts.block_materials is not None and opts.divider is None:
        raise JointlabError("block_materials: blocks of their own materials need a divider")
    mats = (material,) if opts.block_materials is None else tuple(opts.block_materials)
    # The genesis law of each block (the upper block's, if it has its own material, is
    # assigned to its pairs after the walls' law, as the test world's rock below).
    laws = ["genesis"] + [f"genesis_{b}" for b in BLOCKS[1 : len(mats)]]
    emod = material.emod if opts.block_materials is None else np.array([m.emod for m in mats])
    gen = GenesisWorld(
        world=gw,
        # (A Steer only holds the world: making it before the walls changes nothing.)
        steer=_genesis_steer(att, gw),
        mats=mats,
        laws=laws,
        emod=emod,
        wall_law=material.platen_law().model_copy(update={"fric": 0.0}),
        friction=cfg.genesis_friction,
        tol=cfg.equilibrium_ratio,
        # Waves cross the packing in ~sqrt(N) disc diameters; allow generously more.
        max_steps=max(20_000, int(200 * math.sqrt(p.n))),
    )
    gen.set_friction(gen.friction)
    gen.wall_law.define(gw, "genesis_wall")
    gw.set_default_law("genesis")
    for k, name in enumerate(laws[1:], start=1):
        gw.assign_law(k, k, name)
    for p0, p1 in p.segments + p.temporary:
        gw.add_wall(p0, p1, "genesis_wall")
    return gen


def _genesis_steer(att: Attempt, gw: World) -> Steer:
    p, opts = att.placed, att.opts
    if opts.divider is None:
        g = Steer(gw, p.area, att.cfg, att.report)
        # No floater grows past the configured allowance on r_max.
        g.r_cap = np.full(len(gw), att.cfg.floater_radius_factor * float(att.cfg.r_max))
    else:
        g = Steer(gw, p.area, att.cfg, att.report, p.groups, p.areas)
        if opts.floaters_across:
            g.across = True
            g.temporary = list(range(len(p.segments), len(p.segments) + len(p.temporary)))
            # Floaters along the divider grow towards their own block (its contacts do not
            # count), some round after round in its corners: no more than the allowance past
            # the block's range.
            r_max = np.array([b.r_max for b in p.bands])[p.groups]
            g.r_cap = att.cfg.floater_radius_factor * r_max
    g.walls = pk.wall_lines(p.segments)
    return g


def grow_radii(att: Attempt) -> None:
    """Step 1: radius expansion in stages to the final radii (the porosity is on target from
    here on)."""
    gen, radii, n = att.gen, att.placed.radii, att.placed.n
    gw, g, tol, max_steps = gen.world, gen.steer, gen.tol, gen.max_steps
    s = pk.START_SCALE
    while s < 1.0:
        s = min(1.0, s * STAGE_GROWTH)
        gw.set_radii(radii * s)
        gw.set_velocities(np.zeros((n, 2)))
        # Intermediate stages only need their overlaps resolved, the last one equilibrium.
        last = s >= 1.0
        q = g.settle(tol if last else 10 * tol, max_steps if last else max_steps // 4)
        att.report("expansion", dict(scale=s, ratio=q, steps=g.steps))
    gw.set_radii(radii)


def install_stress_lowering_friction(att: Attempt) -> None:
    """Steps 2-4: at the current genesis friction, install the locked-in isotropic stress by
    a uniform radius scale and eliminate floaters (alternately: growing floaters adds stress,
    lowering the stress frees discs). The porosity this leaves falls as the friction falls (a
    less frictional skeleton jams denser), so the friction is lowered step by step until the
    porosity is on target (Chareyre et al. 2002's porosity control)."""
    cfg, gen = att.cfg, att.gen
    g = gen.steer
    target = cfg.isotropic_stress
    gen.aim = target if target > 0 else JAMMED_STRAIN * att.material.emod
    gen.stress_tol = cfg.isotropic_stress_tolerance / 2
    # A seated floater's contacts overlap as much as the locked-in stress presses the others
    # (strain sigma0 / E: 1e-4 at 1 GPa and 0.1 MPa, FLOATER_OVERLAP).
    g.seat_strain = gen.aim / float(np.max(gen.emod))
    seat = cfg.floater_elimination == "seat"
    mu = gen.friction
    while True:
        stress_and_floaters(g, gen.aim, gen.stress_tol, gen.emod, gen.max_steps, seat)
        n_now = g.porosity()
        att.report("friction", dict(friction=mu, porosity=n_now, steps=g.steps))
        if n_now <= cfg.porosity + cfg.porosity_tolerance / 2 or mu == 0:
            break
        mu = mu * FRICTION_FACTOR if mu * FRICTION_FACTOR >= MIN_FRICTION else 0.0
        gen.set_friction(mu)
        g.settle(gen.tol, gen.max_steps)
    gen.friction = mu


def make_test_world(att: Attempt) -> TestWorld:
    """Step 5: the test world, with fresh contacts of the rock law (the material's friction)
    and platens. Its normal forces equal the genesis ones (same deformability stiffness,
    absolute normal force); the genesis shear forces (at most mu Fn, mu small by now) are not
    carried over, so the world settles once more, its stress is installed, and the bonds go in."""
    cfg, opts, p, gen = att.cfg, att.opts, att.placed, att.gen
    fw = World(gen.world.positions, gen.world.radii, cfg.density, p.groups, threads=opts.threads)
    gen.mats[0].rock_law().define(fw, "rock")
    att.material.platen_law().define(fw, "platen")
    fw.set_default_law("rock")
    wall_ids = [fw.add_wall(p0, p1, "platen") for p0, p1 in p.segments]
    temporary_ids: list[int] = []
    if opts.before_bonds is not None:
        opts.before_bonds(fw)
    if opts.divider is None:
        f = Steer(fw, p.area, cfg, att.report)
    else:
        # The blocks stay apart until they are bonded (the improved shear box genesis study,
        # section 4, steps 1-4): an unbonded block let go of its wall relaxes by ~sigma0 / E,
        # which unjams a packing at sigma0 / E ~ 1e-4, and its boundary discs then wander into
        # the hollows of the other block's surface. The temporary wall comes after its own law,
        # so the laws and walls that stay are numbered as without it.
        gen.wall_law.define(fw, "divider")
        temporary_ids = [fw.add_wall(p0, p1, "divider") for p0, p1 in p.temporary]
        # The upper block's own rock, if any, after every law the lab tests number.
        for k, m in enumerate(gen.mats[1:], start=1):
            m.rock_law().define(fw, ROCK_LAWS[k])
            fw.assign_law(k, k, ROCK_LAWS[k])
        f = Steer(fw, p.area, cfg, att.report, p.groups, p.areas)
    f.settle(gen.tol, gen.max_steps)
    f.install_stress(gen.aim, gen.stress_tol, gen.emod, gen.max_steps)
    gap = cfg.bond_gap_ratio * float(fw.radii.min())
    # bonded=False leaves an unbonded granular specimen of the same packing (a control: it
    # must have no tensile strength).
    bonds = (
        sum(fw.install_bonds(ROCK_LAWS[k], gap) for k in range(len(gen.mats))) if opts.bonded else 0
    )
    return TestWorld(fw, f, wall_ids, temporary_ids, bonds)


def seat_left_floaters(att: Attempt, tw: TestWorld, spent: int) -> tuple[TestWorld, int]:
    """Step 6, the fallback of the default ("grow_then_seat", single packings): a specimen
    the growth left with too many floaters (stiff rock at a small locked-in stress,
    docs/specimen.md) is given up; the genesis world, where the growth ended, seats its
    floaters in one round, its stress is installed again, and the test world is made again
    from it, until the specimen meets the target (at most floater_rounds times). The check is
    the final one (bonded pairs count as contacts): the genesis world's own count, of touching
    contacts only, kept 2-4 seated discs of 1500 flickering round after round at overlaps of
    sigma0 / E ~ 1e-6 r, which the bond gap covers. A specimen that met the target by growth
    is the one "grow" makes, bit for bit. Returns the test world and the steps spent on the
    given-up ones."""
    cfg, gen = att.cfg, att.gen
    g = gen.steer
    fallback = cfg.floater_elimination == "grow_then_seat" and att.opts.divider is None
    for _ in range(cfg.floater_rounds if fallback else 0):
        left = floating_fraction(tw.world, cfg)
        if left <= cfg.floating_max_fraction:
            break
        att.report("seating", dict(floating_fraction=left, steps=g.steps))
        floaters, pw = find_floaters(g, cfg)
        if floaters.size == 0:
            break
        floater_round(g, cfg, floaters, pw, True, gen.max_steps)
        g.install_stress(gen.aim, gen.stress_tol, gen.emod, gen.max_steps)
        spent += tw.steer.steps
        tw = make_test_world(att)
    return tw, spent


def check_porosity(att: Attempt, tw: TestWorld, spent: int) -> float:
    """The final porosity (nothing after this scales a radius), checked before the hooks;
    raises PorosityMissed off the target."""
    cfg = att.cfg
    r_now = tw.world.radii
    porosity = 1.0 - float(np.sum(np.pi * r_now * r_now)) / att.placed.area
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
            Earlier(att.log, att.gen.steer.steps + spent + tw.steer.steps),
        )
    return porosity


def release(att: Attempt, tw: TestWorld) -> None:
    """Remove the divider (the blocks come to rest on each other through the contacts across:
    smooth joints, if before_bonds added the joint), seat the upper block if asked, run
    after_bonds, and let the world settle again after either; then stop every disc."""
    opts, gen, fw, f = att.opts, att.gen, tw.world, tw.steer
    if opts.divider is not None:
        fw.remove_walls(tw.temporary)
        if opts.seat:
            top = tw.wall_ids[2]
            seat_upper_block(
                f, top, att.placed.width, gen.aim, gen.stress_tol, gen.tol, gen.max_steps
            )
    if opts.after_bonds is not None:
        opts.after_bonds(fw)
    if opts.divider is not None or opts.after_bonds is not None:
        f.settle(gen.tol, gen.max_steps)
        att.report("released", dict(stress_pa=st.mean_stress(fw, att.placed.area), steps=f.steps))
    n = att.placed.n
    fw.set_velocities(np.zeros((n, 2)))
    fw.set_angular_velocities(np.zeros(n))


def seat_upper_block(
    g: Steer, top: int, width: float, aim: float, tol: float, ratio: float, max_steps: int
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
