"""A specimen with one joint across it, made from a :class:`JointConfig`.

``build_jointed_specimen(packing, material, joint)`` is the one entry point every jointed test
(direct shear, closure) uses. Methods: ``"cut"`` (one packing, cut along the profile) and
``"shear_box"`` (the blocks generated apart against the profile as a temporary wall, each with
its own radius range; the improved shear box genesis study). docs/specimen.md compares them.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from jointlab.profiles import Profile, ProfileError
from jointlab.profiles.generate import STEEP_ASPERITY_DEG
from jointlab.specimen.config import MaterialConfig, PackingConfig
from jointlab.specimen.divider import BLOCKS, Divider
from jointlab.specimen.genesis import Specimen, build_specimen
from jointlab.specimen.genesis_stages import ROCK_LAWS
from jointlab.specimen.interface import interface_numbers
from jointlab.specimen.joint_config import JointConfig
from jointlab.specimen.joints import (
    JointError,
    add_joint,
    block_ranges,
    check_max_closure,
    profile_polyline,
    shear_box_divider,
)
from jointlab.specimen.steering import Progress

# The joint's law in the world (rock 0 and platen 1 come first).
JOINT_LAW = "joint"
# The laws of a jointed specimen's world by index (World.define_law numbers them as they are
# defined): the rock and the platens (genesis), the joint (added before the bonds, or cut after
# them), then with shear box genesis the temporary divider's and the upper block's own rock.
# The legend of the ``law`` codes in the VTK contacts files (docs/results.md).
LAW_NAMES = (ROCK_LAWS[0], "platen", JOINT_LAW, "divider", ROCK_LAWS[1])


@dataclass
class JointedSpecimen:
    """The specimen, the joint's index in the world, its polyline (m, specimen frame, from the
    left edge to the right one) and the side of every disc (True: above the joint, side 2 of
    docs/models/smooth_joint.md). ``block_porosity``: 1 - (disc area) / (block area) of the discs on
    each side ("lower", "upper"; a cut specimen's discs straddling the profile count whole on
    their centre's side). ``joint_bonds``: bonded smooth joints (a joint law with strengths)."""

    specimen: Specimen
    joint: int
    polyline: np.ndarray
    upper: np.ndarray
    config: JointConfig
    block_porosity: dict[str, float] = field(default_factory=dict)
    joint_bonds: int = 0

    @property
    def world(self):
        return self.specimen.world

    @property
    def length(self) -> float:
        """Projected length of the joint on x (m): the length shear stresses are taken over."""
        return float(self.polyline[-1, 0] - self.polyline[0, 0])

    def normalize_sections(self) -> float:
        """With ``sj_sections = "joint_length"``: scale the joint's contact sections so that
        those carrying load now add up to the joint's length (engine
        ``World.normalize_joint_sections``); returns the factor (1 with ``"disc"``). Call it at
        the reference state of a test: a seated or consolidated joint."""
        if self.config.law.sj_sections == "disc":
            return 1.0
        return float(self.world.normalize_joint_sections(self.joint))

    @property
    def section_scale(self) -> float:
        """The joint's section factor now (1 until normalised)."""
        return float(self.world.joint_section_scale(self.joint))

    def contacts_across(self) -> int:
        """Contacts between discs on opposite sides of the joint, now."""
        c = self.world.contacts()
        return int(np.sum(self.upper[c["a"]] != self.upper[c["b"]]))

    def summary(self) -> dict:
        """The specimen's numbers, the joint's, each block's porosity and how the blocks meet
        (:func:`jointlab.specimen.interface.interface_numbers`)."""
        return (
            self.specimen.summary()
            | dict(
                joint_method=self.config.method,
                joint_length_m=self.length,
                upper_particles=int(self.upper.sum()),
                lower_particles=int((~self.upper).sum()),
                joint_contacts=self.contacts_across(),
                joint_bonds=self.joint_bonds,
            )
            | {f"porosity_{k}": v for k, v in self.block_porosity.items()}
            | interface_numbers(self)
        )


def build_jointed_specimen(
    packing: PackingConfig,
    material: MaterialConfig,
    joint: JointConfig,
    *,
    threads: int = 1,
    progress: Progress | None = None,
    base_dir: Path | None = None,
) -> JointedSpecimen:
    """Generate the bonded specimen with the joint in it (``base_dir``: where a relative
    profile path is looked up, normally the config file's folder). Raises JointError, before
    any genesis, for a joint that does not fit the specimen. The same configs give the same
    specimen bit for bit, whatever ``threads`` is."""
    width, height = packing.size
    poly, divider = joint_geometry(packing, joint, base_dir)
    index: list[int] = []

    def add(world) -> None:
        index.append(add_joint(world, poly, joint.law, law=JOINT_LAW))

    if joint.method == "shear_box":
        # The joint goes in before the test world's first contacts and bonds: every contact
        # across is a smooth joint from the start and install_bonds("rock") finds none across.
        hooks = dict(
            divider=divider,
            before_bonds=add,
            block_materials=joint.block_materials(material),
            floaters_across=joint.floaters_across_divider,
            seat=joint.seat_after_release,
        )
    else:
        # One packing, bonded, then cut: the bonds across go and their contacts become joints,
        # and the packing as cut is the joint's reference (its two surfaces, unloaded).
        def cut(world) -> None:
            add(world)
            world.set_joint_reference(index[-1])

        hooks = dict(after_bonds=cut)
    spec = build_specimen(packing, material, threads=threads, progress=progress, **hooks)
    j = index[0]
    w = spec.world
    joint_bonds = 0
    if joint.law.bonded:
        # A bonded smooth joint (PFC's sj_ten / sj_coh): bond the joint contacts that touch, with
        # the rock's installation gap.
        joint_bonds = w.install_bonds(JOINT_LAW, packing.bond_gap_ratio * spec.r_min)
    # Checking stays on while the specimen is made; off, contacts that form across the joint
    # from now on are rock contacts (the joint was "only a cut made once").
    w.joint_side_checking = joint.side_checking
    upper = ((w.joint_sides >> j) & 1).astype(bool)
    areas = divider.block_areas(width, height)
    solid = np.pi * w.radii**2
    porosity = {
        name: 1.0 - float(np.sum(solid[upper == bool(k)])) / float(areas[k])
        for k, name in enumerate(BLOCKS)
    }
    return JointedSpecimen(spec, j, divider.polyline, upper, joint, porosity, joint_bonds)


def joint_geometry(
    packing: PackingConfig, joint: JointConfig, base_dir: Path | None = None
) -> tuple[np.ndarray, Divider]:
    """The joint's polyline across the specimen and the divider of its two blocks, with every
    check a joint gets before genesis (it fits the specimen, its closure limit, its blocks);
    cheap, so a command runs it before it makes a run folder. Raises JointError."""
    if packing.shape != "rectangle":
        raise JointError("joint: only rectangular specimens take a joint across them")
    width, height = packing.size
    try:
        profile = joint.profile.build(width, base_dir)
    except ProfileError as e:
        raise JointError(f"joint.profile: {e}") from None
    if joint.profile.kind == "file":
        _warn_if_steep(profile, joint.profile.path.name)
    poly = profile_polyline(
        profile, width, height, level=joint.level, source=joint.profile.unit_hint()
    )
    check_max_closure(joint.law, _smallest_radii(packing, joint))
    if joint.method == "shear_box":
        return poly, shear_box_divider(poly, packing, lower=joint.lower, upper=joint.upper)
    return poly, Divider(poly, (packing.r_min, packing.r_max), (packing.r_min, packing.r_max))


def _warn_if_steep(profile: Profile, name: str) -> None:
    # A digitised profile with a near-vertical segment is most often a digitising slip (a
    # point entered twice with different heights); the generators warn about their own teeth.
    angles = np.abs(profile.segment_angles_deg)
    k = int(np.argmax(angles))
    if angles[k] > STEEP_ASPERITY_DEG:
        warnings.warn(
            f"joint.profile: {name} has a segment at {angles[k]:.3g} deg (x = "
            f"{profile.x[k] * 1e3:.4g} mm), steeper than {STEEP_ASPERITY_DEG:g} deg: no rock "
            "joint has such; a digitising error?",
            stacklevel=3,
        )


def _smallest_radii(packing: PackingConfig, joint: JointConfig) -> dict[str, float]:
    """The r_min of every radius range the specimen's discs are drawn from, by config field."""
    if joint.method == "shear_box":
        ranges = block_ranges(packing, joint.lower, joint.upper)
        return {
            (f"joint.{name}.r_min" if given else f"packing.r_min, the {name} block's"): r_min
            for name, (given, r_min, _) in ranges.items()
        }
    out = {"packing.r_min": packing.r_min}
    out |= {f"packing.regions {r.name!r} r_min": r.r_min for r in packing.regions}
    return out
