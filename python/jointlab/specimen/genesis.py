"""Bonded-particle specimen genesis (Potyondy & Cundall 2004, with a friction-controlled
porosity after Chareyre et al. 2002). The procedure, its parameters and its sources are in
docs/specimen.md; the engine does every time step, Python only steers between settles.

The same steps make shear box genesis (the improved shear box genesis study): with a
:class:`Divider` the two blocks on either side of it are placed with their own radius ranges and
pressed against it as a temporary wall, which the test world no longer has.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

import jointlab.specimen.stress as st
from jointlab.engine import World
from jointlab.specimen.config import MaterialConfig, PackingConfig
from jointlab.specimen.divider import Divider
from jointlab.specimen.floaters import floating_fraction
from jointlab.specimen.genesis_stages import (
    Attempt,
    Earlier,
    Hook,
    Options,
    PorosityMissed,
    TestWorld,
    check_divider,
    check_porosity,
    grow_radii,
    install_stress_lowering_friction,
    make_genesis_world,
    make_test_world,
    place_discs,
    release,
    seat_left_floaters,
)
from jointlab.specimen.steering import Progress

# The default floater elimination ("auto") seats floaters from the first round, with learned
# stress steps, in a single packing whose locked-in strain sigma0 / E is below this: there
# growth cannot meet the floater target (granite at 0.1 MPa, 1.6e-6: 0.28-0.66% floaters left
# after four rounds) and only pays for the seating that follows it (350k steps at 3k discs
# against 74k seating from the start); every example and calibrated specimen has 4e-5 to 1e-4
# and keeps growth, bit for bit.
SEAT_FIRST_STRAIN = 1e-5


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
            # The discs as made: genesis scales the radii by common factors (porosity, stress)
            # and floater growth may take the largest past the configured r_max, by at most
            # packing.floater_radius_factor.
            radius_min_m=self.r_min,
            radius_max_m=self.r_max,
        )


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
    growing floater counts the other block's discs and grows to at most floater_radius_factor times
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
    opts = Options(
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
            return replace(_build(cfg, material, opts, t0), packing=packing)
        except PorosityMissed as e:
            earlier = e.earlier
            info = dict(reason=str(e), steps=earlier.steps)
            earlier.log.append(("seat_first_given_up", info))
            if progress is not None:
                progress("seat_first_given_up", info)
    return replace(_build(last, material, opts, t0, earlier), packing=packing)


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
    opts: Options,
    t0: float,
    earlier: Earlier | None = None,
) -> Specimen:
    """build_specimen with "auto" resolved: ``packing`` names its floater elimination and
    stress steering. ``earlier``: a given-up attempt, whose log and steps this one carries
    on. Raises PorosityMissed off the porosity target, before any hook but ``before_bonds``.
    The stages are in :mod:`jointlab.specimen.genesis_stages`, in this order."""
    check_divider(packing, opts.divider)
    att = Attempt(packing, material, opts, [] if earlier is None else earlier.log)
    att.placed = place_discs(att)
    att.gen = make_genesis_world(att)
    grow_radii(att)
    install_stress_lowering_friction(att)
    tw = make_test_world(att)
    tw, spent = seat_left_floaters(att, tw, 0 if earlier is None else earlier.steps)
    porosity = check_porosity(att, tw, spent)
    release(att, tw)
    return _specimen(att, tw, porosity, spent, t0)


def _specimen(att: Attempt, tw: TestWorld, porosity: float, spent: int, t0: float) -> Specimen:
    """The specimen an attempt made, with its final measurements."""
    cfg, p, fw = att.cfg, att.placed, tw.world
    floating = floating_fraction(fw, cfg)
    tensor = st.average_stress(fw, p.area)
    att.report("bonded", dict(bonds=tw.bonds, porosity=porosity, floating_fraction=floating))
    if cfg.shape == "rectangle":
        names = ("bottom", "right", "top", "left")
        walls: dict[str, int | list[int]] = dict(zip(names, tw.wall_ids, strict=True))
    else:
        walls = {"ring": tw.wall_ids}
    r_now = fw.radii
    return Specimen(
        world=fw,
        shape=cfg.shape,
        width=p.width,
        height=p.height,
        diameter=cfg.diameter,
        area=p.area,
        walls=walls,
        groups={i: b.name for i, b in enumerate(p.bands)},
        porosity=porosity,
        particles=p.n,
        bonds=tw.bonds,
        floating_fraction=floating,
        isotropic_stress_pa=float(np.trace(tensor) / 2),
        stress_tensor_pa=tensor,
        seed=cfg.seed,
        seconds=time.perf_counter() - t0,
        genesis_friction=att.gen.friction,
        genesis_steps=att.gen.steer.steps + spent + tw.steer.steps,
        r_min=float(r_now.min()),
        r_max=float(r_now.max()),
        packing=cfg,
        material=att.material,
        log=att.log,
        divider=att.opts.divider,
        block_materials=att.opts.block_materials,
        floater_method=f"{cfg.floater_elimination}, {cfg.stress_steering} stress steps",
    )
