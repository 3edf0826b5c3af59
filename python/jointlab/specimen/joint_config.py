"""Config models of a joint: its profile, its smooth-joint law, how it is made.

In a TOML config these are the ``[joint]`` table with ``[joint.profile]``, ``[joint.law]`` and,
for shear box genesis with non-unified sizes, ``[joint.upper]`` / ``[joint.lower]``::

    [joint]
    method = "shear_box"          # or "cut"
    level = "50 mm"               # mean elevation of the profile; default mid-height
    [joint.profile]
    kind = "sawtooth"             # planar | sawtooth | jrc | sinusoid | file
    angle = 20                    # deg
    base = "25 mm"
    [joint.law]
    sj_kn = "11.6 GPa/m"
    sj_ks = "4.5 GPa/m"
    sj_fric = 0.7
    # sj_formulation = "pfc"     # PFC's smooth joint (incremental closure, unloaded start)
    [joint.upper]                 # radius range of the block above (default: the packing's)
    r_min = "0.3 mm"
    r_max = "0.75 mm"
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Literal

import pydantic
from pydantic import Field, model_validator

from jointlab.config import FrozenModel
from jointlab.laws import SmoothJointLaw
from jointlab.profiles import Profile
from jointlab.specimen.config import MaterialConfig
from jointlab.units import Angle, Length, StiffnessPerArea, Stress

_STIFFNESS = pydantic.TypeAdapter(StiffnessPerArea)


class SmoothJointConfig(FrozenModel):
    """Smooth-joint micro-parameters (PFC names; docs/models/smooth_joint.md). The improved
    shear box genesis study's Table 1 (SBG, mortar): sj_kn 11.6 GPa/m, sj_ks 4.5 GPa/m, sj_fric 0.7.

    The normal stiffness is either linear (``sj_kn``) or the Barton-Bandis closure (all four of
    ``sj_bb_kini``, ``sj_bb_vm``, ``sj_bb_kwall``, ``sj_bb_dmax``; the improved shear box genesis
    study's Table 4: 6 GPa/m, 0.397 mm, 100 GPa/m, 0.3 mm).

    ``sj_formulation``: ``"jointlab"`` (default) or ``"pfc"``: the defaults of the next two
    options. ``"pfc"`` is PFC's smooth joint, kept bit for bit for users who must reproduce PFC
    numbers (the incremental closure, every new contact unloaded); ``"jointlab"`` is the
    geometric closure with the mobilised start, the formulation in which a joint's closure and
    its shear state belong to the two blocks, not to the pairs of discs that happen to touch
    (docs/models/smooth_joint.md, "Default formulation", has the argument and the numbers of
    both). Either option may still be set on its own.

    ``sj_closure``: ``"geometric"`` takes the closure from the two discs' positions along the
    joint normal, so the blocks act as two surfaces whatever contacts come and go: in shear box
    genesis the overlap of the discs' extents, in a cut specimen the discs' approach since the
    cut (the packing as cut is the joint's reference; engine ``sj_geom = True``).
    ``"incremental"`` (PFC's) accumulates the closure from the moment two discs touch, so a pair
    that meets sideways while the blocks interpenetrate starts unloaded and a sliding joint
    sinks contact after contact.

    ``sj_shear_start``: ``"mobilised"`` keeps a young contact's shear force at least at the
    joint's mean mobilisation times its friction limit while its normal force grows (engine
    ``sj_mob = True``; docs/models/smooth_joint.md, "Mobilised start"): a sliding joint whose
    contacts part before they are mobilised (a soft ``sj_ks``, a high normal stress) still
    slides at ``sj_fric`` sigma_n. Needs ``sj_ks > 0`` (the default is ``"unloaded"`` where
    ``sj_ks`` is 0: there is no shear force to mobilise). ``"unloaded"`` (PFC's) starts every new
    contact with no shear force.

    ``sj_sections``: ``"joint_length"`` scales every contact's section 2 sj_rmul
    min(r1, r2) by one factor per joint, set when the lab test has seated (closure) or
    consolidated (shear) the joint, so that the contacts then carrying load add up to the joint's
    length: the joint's stiffness per length is then the set one (a cut random packing's
    sections add up to 1.2-1.3 times its length). Contacts that form later get the same factor.
    ``"disc"`` (default for now): PFC's sections, unscaled. docs/models/smooth_joint.md,
    "Sections", says why "joint_length" is not yet the default.
    """

    sj_kn: StiffnessPerArea | None = Field(default=None, gt=0)
    sj_ks: StiffnessPerArea = Field(ge=0)
    sj_fric: float = Field(ge=0)
    sj_da: Angle = Field(default=0.0, ge=0, lt=math.pi / 2)
    sj_rmul: float = Field(default=1.0, gt=0)
    # Bonded joints: strengths (Pa) and friction angle; none given = an unbonded joint.
    sj_ten: Stress | None = Field(default=None, gt=0)
    sj_coh: Stress | None = Field(default=None, gt=0)
    sj_fa: Angle = Field(default=0.0, ge=0, lt=math.pi / 2)
    # Barton-Bandis closure.
    sj_bb_kini: StiffnessPerArea | None = Field(default=None, gt=0)
    sj_bb_vm: Length | None = Field(default=None, gt=0)
    sj_bb_kwall: StiffnessPerArea | None = Field(default=None, gt=0)
    sj_bb_dmax: Length | None = Field(default=None, gt=0)
    sj_formulation: Literal["jointlab", "pfc"] = "jointlab"
    # Defaults: sj_formulation's choice (filled in below, before validation).
    sj_closure: Literal["incremental", "geometric"] = "geometric"
    sj_sections: Literal["joint_length", "disc"] = "disc"
    sj_shear_start: Literal["unloaded", "mobilised"] = "unloaded"

    @model_validator(mode="before")
    @classmethod
    def _formulation_defaults(cls, data):
        if not isinstance(data, dict):
            return data
        pfc = data.get("sj_formulation") == "pfc"
        data = dict(data)
        data.setdefault("sj_closure", "incremental" if pfc else "geometric")
        if "sj_shear_start" not in data and not pfc:
            try:
                ks = _STIFFNESS.validate_python(data.get("sj_ks"))
            except pydantic.ValidationError:
                ks = 0.0  # the field's own check names it
            data["sj_shear_start"] = "mobilised" if ks > 0 else "unloaded"
        return data

    @model_validator(mode="after")
    def _normal_stiffness(self) -> SmoothJointConfig:
        bb = [self.sj_bb_kini, self.sj_bb_vm, self.sj_bb_kwall, self.sj_bb_dmax]
        n_bb = sum(v is not None for v in bb)
        if self.sj_kn is not None and n_bb:
            raise ValueError("give either sj_kn or the Barton-Bandis sj_bb_* set, not both")
        if self.sj_kn is None and n_bb != 4:
            raise ValueError(
                "the joint needs a normal stiffness: sj_kn, or all four of sj_bb_kini, "
                "sj_bb_vm, sj_bb_kwall, sj_bb_dmax (Barton-Bandis closure)"
            )
        if n_bb == 4 and not self.sj_bb_dmax < self.sj_bb_vm:
            raise ValueError(
                f"sj_bb_dmax ({self.sj_bb_dmax} m) must be below sj_bb_vm ({self.sj_bb_vm} m), "
                "the closure limit of the hyperbola"
            )
        if self.sj_shear_start == "mobilised" and not self.sj_ks > 0:
            raise ValueError(
                "sj_shear_start = 'mobilised' needs sj_ks > 0: the shear spring holds the "
                "mobilised force"
            )
        return self

    @property
    def barton_bandis(self) -> bool:
        return self.sj_kn is None

    @property
    def bonded(self) -> bool:
        return self.sj_ten is not None or self.sj_coh is not None

    def engine_law(self) -> SmoothJointLaw:
        """The joint's contact law as the engine takes it."""
        p: dict = dict(
            sj_ks=self.sj_ks, sj_fric=self.sj_fric, sj_da=self.sj_da, sj_rmul=self.sj_rmul
        )
        if self.barton_bandis:
            p |= dict(
                sj_bb_kini=self.sj_bb_kini,
                sj_bb_vm=self.sj_bb_vm,
                sj_bb_kwall=self.sj_bb_kwall,
                sj_bb_dmax=self.sj_bb_dmax,
            )
        else:
            p["sj_kn"] = self.sj_kn
        if self.bonded:
            p |= dict(sj_ten=self.sj_ten or 0.0, sj_coh=self.sj_coh or 0.0, sj_fa=self.sj_fa)
        return SmoothJointLaw(
            **p,
            sj_geom=self.sj_closure == "geometric",
            sj_mob=self.sj_shear_start == "mobilised",
        )


class ProfileConfig(FrozenModel):
    """Where the joint's profile comes from. Its length defaults to the specimen width.

    - ``planar``: a straight joint, inclined by ``angle`` (deg, counter-clockwise; default 0).
    - ``sawtooth``: regular teeth of asperity ``angle`` and ``base`` (or ``count`` teeth).
    - ``jrc``: a PHV random profile of roughness ``jrc`` (eq. 2 of the soft gypsum joint study),
      from ``seed``.
    - ``sinusoid``: ``amplitude`` and ``wavelength``.
    - ``file``: a digitised profile (.csv/.txt/.dxf), coordinates in ``unit``.
    """

    kind: Literal["planar", "sawtooth", "jrc", "sinusoid", "file"] = "planar"
    angle: Angle | None = None
    base: Length | None = Field(default=None, gt=0)
    count: int | None = Field(default=None, ge=1)
    jrc: float | None = Field(default=None, ge=0, le=20)
    seed: int = Field(default=0, ge=0)
    amplitude: Length | None = Field(default=None, gt=0)
    wavelength: Length | None = Field(default=None, gt=0)
    path: Path | None = None
    unit: Literal["m", "mm"] | None = None

    @model_validator(mode="after")
    def _fields_of_kind(self) -> ProfileConfig:
        need = {
            "sawtooth": ["angle"],
            "jrc": ["jrc"],
            "sinusoid": ["amplitude", "wavelength"],
            "file": ["path"],
        }.get(self.kind, [])
        missing = [f for f in need if getattr(self, f) is None]
        if missing:
            raise ValueError(f"profile kind {self.kind!r} needs {', '.join(missing)}")
        if self.kind == "sawtooth" and self.base is None and self.count is None:
            raise ValueError("profile kind 'sawtooth' needs base (tooth length) or count")
        if self.kind == "planar" and self.angle is not None and abs(self.angle) >= math.pi / 3:
            raise ValueError("profile: a planar joint steeper than 60 deg does not cross a box")
        return self

    def unit_hint(self) -> str | None:
        """For a file profile, which unit it is read in and what sets it (for messages about
        a profile whose size is off by a unit factor); None for a generated one."""
        if self.kind != "file":
            return None
        name = self.path.name
        if self.unit is not None:
            return f"{name} is read in {self.unit}, as joint.profile.unit says"
        header = "$INSUNITS" if self.path.suffix.lower() == ".dxf" else "x_mm, y_mm"
        return (
            f"{name} is read in the unit its header names ({header}), else in m; "
            "joint.profile.unit = 'mm' or 'm' sets it"
        )

    def build(self, length: float, base_dir: Path | None = None) -> Profile:
        """The profile, x from 0 over at least ``length`` m (a file is used as it is)."""
        from jointlab.profiles import generate as gen
        from jointlab.profiles.io import read_profile

        if self.kind == "planar":
            # Three points: a Profile needs them for its roughness measures.
            t = math.tan(self.angle or 0.0)
            return Profile([0.0, length / 2, length], [0.0, length * t / 2, length * t])
        if self.kind == "sawtooth":
            deg = math.degrees(self.angle)
            if self.base is not None:
                count = self.count or max(1, math.ceil(length / self.base - 1e-9))
                return gen.sawtooth_profile(deg, self.base, count=count)
            return gen.sawtooth_profile(deg, count=self.count, length=length)
        if self.kind == "jrc":
            return gen.phv_profile(self.jrc, length, seed=self.seed, level=True)
        if self.kind == "sinusoid":
            return gen.sinusoid_profile(self.amplitude, self.wavelength, length)
        path = self.path if base_dir is None or self.path.is_absolute() else base_dir / self.path
        return read_profile(path, self.unit)


# Material fields that belong to the whole specimen: the platens touch both blocks.
SPECIMEN_ONLY = ("platen_emod", "platen_fric")


class BlockSizes(FrozenModel):
    """Radius range of one block in shear box genesis (the improved shear box genesis study's
    non-unified generation) and, optionally, its own rock micro-parameters (that study's Table 2
    gives each block its own):
    ``material`` holds only the fields that differ from the specimen's ``[material]``; the rest
    are the specimen's."""

    r_min: Length = Field(gt=0)
    r_max: Length = Field(gt=0)
    material: MaterialConfig | None = None

    @model_validator(mode="after")
    def _order(self) -> BlockSizes:
        if not self.r_min < self.r_max:
            raise ValueError(f"r_min ({self.r_min} m) must be smaller than r_max ({self.r_max} m)")
        if self.material is not None:
            for name in SPECIMEN_ONLY:
                if name in self.material.model_fields_set:
                    raise ValueError(
                        f"material.{name}: the platens touch both blocks; set it in the "
                        "specimen's [material], not in a block's"
                    )
        return self

    def block_material(self, base: MaterialConfig) -> MaterialConfig:
        """The specimen's material with this block's fields in place of its own."""
        if self.material is None:
            return base
        given = {k: getattr(self.material, k) for k in self.material.model_fields_set}
        return base.model_copy(update=given)


class JointConfig(FrozenModel):
    """One joint across a rectangular specimen and how it is made.

    ``method = "shear_box"`` (default, as in the improved shear box genesis study): the two blocks
    are generated apart against a temporary wall along the profile, each with its own radius range
    (``upper`` / ``lower``, default the packing's), then merged. ``"cut"``: one packing, cut along
    the profile.
    ``side_checking`` (default on) makes every contact that ever forms across the joint a smooth
    joint; switch it off only to see why it matters.
    """

    profile: ProfileConfig = Field(default_factory=ProfileConfig)
    law: SmoothJointConfig
    level: Length | None = None
    method: Literal["shear_box", "cut"] = "shear_box"
    side_checking: bool = True
    upper: BlockSizes | None = None
    lower: BlockSizes | None = None
    # Opt-in shear box genesis changes (docs/specimen.md, "Floaters and seating"): off, the
    # specimen is bit for bit the one made before them. On, they cut the floaters left after
    # release (9% -> 0.14% planar) but change the joint's contacts across, which two checks of
    # tests/lab/test_shear_joint.py calibrated on the default specimens do not pass.
    floaters_across_divider: bool = False
    seat_after_release: bool = False

    def block_materials(self, base: MaterialConfig) -> tuple[MaterialConfig, MaterialConfig] | None:
        """Each block's material (lower, upper: the group order), or None when neither block
        has a material of its own (one rock law for both, as before)."""
        blocks = (self.lower, self.upper)
        if all(b is None or b.material is None for b in blocks):
            return None
        return tuple(base if b is None else b.block_material(base) for b in blocks)

    @model_validator(mode="after")
    def _sizes_need_shear_box(self) -> JointConfig:  # and block materials with them
        if self.method == "cut" and (self.upper is not None or self.lower is not None):
            raise ValueError(
                "joint.upper / joint.lower radius ranges need method = 'shear_box' (a cut "
                "specimen is one packing)"
            )
        for name in ("floaters_across_divider", "seat_after_release"):
            if self.method == "cut" and getattr(self, name):
                raise ValueError(f"joint.{name} needs method = 'shear_box' (a cut has no divider)")
        return self
