"""Config models of a bonded-particle specimen: the packing and the rock's micro-parameters.

Every physical field accepts SI floats or strings with units ("0.25 mm", "62 GPa"). Unknown
keys are errors (:class:`~jointlab.config.StrictModel`) so a misspelt parameter never silently
falls back to a default. Defaults, with the reasons for each, are listed in docs/specimen.md.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from jointlab.config import FrozenModel
from jointlab.laws import LinearLaw, ParallelBondLaw
from jointlab.units import Angle, Density, Length, Stress


class Region(FrozenModel):
    """A horizontal band y_min <= y < y_max whose discs take their own radius range (the
    three layers of the soft gypsum joint study, the two blocks of the improved shear box
    genesis study's non-unified generation)."""

    name: str
    y_min: Length
    y_max: Length
    r_min: Length = Field(gt=0)
    r_max: Length = Field(gt=0)

    @model_validator(mode="after")
    def _ranges(self) -> Region:
        if not self.y_min < self.y_max:
            raise ValueError(
                f"region {self.name!r}: y_min ({self.y_min}) must be below y_max ({self.y_max})"
            )
        if not self.r_min < self.r_max:
            raise ValueError(
                f"region {self.name!r}: r_min ({self.r_min}) must be smaller than "
                f"r_max ({self.r_max}); swap them"
            )
        return self


class PackingConfig(FrozenModel):
    """Geometry and genesis of the disc packing.

    The rectangle spans [0, width] x [0, height]; the disc of diameter ``diameter`` is centred
    at (diameter / 2, diameter / 2). Porosity is the 2D porosity 1 - sum(pi r^2) / A of the
    container (overlaps, ~1e-4 r at lab stresses, are not subtracted, as in PFC).
    """

    shape: Literal["rectangle", "disc"] = "rectangle"
    width: Length | None = Field(default=None, gt=0)
    height: Length | None = Field(default=None, gt=0)
    diameter: Length | None = Field(default=None, gt=0)
    # Potyondy & Cundall (2004) PFC2D: R_max / R_min = 1.66.
    r_min: Length = Field(gt=0)
    r_max: Length = Field(gt=0)
    regions: list[Region] = Field(default_factory=list)
    # 0.16 is P&C (2004)'s PFC2D porosity; it is also where a frictionless genesis of radius
    # ratio 1.66 ends (jammed at ~0.168, floaters filled in: ~0.164 at 1k discs).
    porosity: float = Field(default=0.16, gt=0.0, lt=1.0)
    porosity_tolerance: float = Field(default=0.005, gt=0.0, lt=0.1)
    density: Density = Field(default=2650.0, gt=0)
    seed: int = Field(default=0, ge=0)  # numpy's generators take non-negative seeds
    floating_min_contacts: int = Field(default=3, ge=1, le=6)
    floating_max_fraction: float = Field(default=0.001, ge=0.0, lt=1.0)
    # Stress installations and floater eliminations alternate at most this many times (each
    # elimination adds stress, the next installation frees discs again). 4 is what the
    # specimens were always made with; more can leave fewer floaters (docs/specimen.md) but
    # changes the specimen, so it is opt-in.
    floater_rounds: int = Field(default=4, ge=1, le=64)
    # How a floater gets its contacts: "grow" in place until it reaches its neighbours, or
    # "seat" it in the hole of its neighbours (moved to touch three, overlapping each by the
    # locked-in strain), which keeps a stiff packing at its stress (docs/specimen.md).
    # "grow_then_seat": grow, and only if the specimen then has more floaters than
    # floating_max_fraction (stiff rock), seat the rest and make it again; a specimen that met
    # the target by growth is the one "grow" makes, bit for bit. Shear box genesis grows only.
    # "auto": "seat" with learned stress steps for stiff rock at a small locked-in stress
    # (sigma0 / E < 1e-5, single packings), where growth cannot meet the floater target;
    # "grow_then_seat" where that misses the porosity (small boxes) and everywhere else.
    floater_elimination: Literal["auto", "grow_then_seat", "grow", "seat"] = "auto"
    # How far past r_max a floater may grow (a factor on the largest radius of its block or
    # band): the one allowance on the configured radius range. 1.2 was shear box genesis's
    # cap; a cut specimen's floaters grew without one (the demo's to 1.08 r_max).
    floater_radius_factor: float = Field(default=1.2, ge=1.0, le=2.0)
    # Stress installation steps: "affine" (the contacts' stiffness as if nothing moved; they
    # undershoot by ~0.3) or "learned" (divided by the response the last step met); "auto":
    # learned where "auto" seats floaters from the start, affine elsewhere.
    stress_steering: Literal["auto", "affine", "learned"] = "auto"
    # Locked-in isotropic stress (Pa, compression positive); 0 skips installation.
    isotropic_stress: Stress = Field(default=0.0, ge=0.0)
    isotropic_stress_tolerance: float = Field(default=0.02, gt=0.0, lt=0.5)
    # Friction of the genesis contacts. 0 is P&C's frictionless genesis; > 0 starts a friction
    # reduction (Chareyre et al. 2002) that can reach looser porosities (docs/specimen.md).
    genesis_friction: float = Field(default=0.0, ge=0.0, le=2.0)
    # Equilibrium: mean unbalanced force / mean contact normal force below this.
    equilibrium_ratio: float = Field(default=1e-3, gt=0.0, lt=0.1)
    # Bonds go on pairs whose gap is at most this fraction of the smallest radius.
    bond_gap_ratio: float = Field(default=1e-3, ge=0.0, lt=0.2)

    @model_validator(mode="after")
    def _geometry(self) -> PackingConfig:
        if not self.r_min < self.r_max:
            raise ValueError(
                f"r_min ({self.r_min} m) must be smaller than r_max ({self.r_max} m); swap them"
            )
        if self.shape == "rectangle":
            if self.width is None or self.height is None:
                raise ValueError("shape 'rectangle' needs width and height")
            if self.diameter is not None:
                raise ValueError("diameter is for shape 'disc'; a rectangle takes width/height")
            lo, hi = 0.0, self.height
            small = min(self.width, self.height)
        else:
            if self.diameter is None:
                raise ValueError("shape 'disc' needs diameter")
            if self.width is not None or self.height is not None:
                raise ValueError("width/height are for shape 'rectangle'; a disc takes diameter")
            lo, hi = 0.0, self.diameter
            small = self.diameter
        if self.r_max * 4 > small:
            raise ValueError(
                f"r_max ({self.r_max} m) is too large for the specimen (smallest size "
                f"{small} m): need at least 2 discs across"
            )
        bands = sorted(self.regions, key=lambda r: r.y_min)
        names = [r.name for r in bands]
        if len(set(names)) != len(names):
            raise ValueError(f"regions: names must be unique, got {names}")
        for r in bands:
            if r.y_min < lo - 1e-12 or r.y_max > hi + 1e-12:
                raise ValueError(
                    f"region {r.name!r} ({r.y_min} to {r.y_max} m) lies outside the specimen "
                    f"(y from {lo} to {hi} m)"
                )
        for a, b in zip(bands, bands[1:], strict=False):
            if b.y_min < a.y_max:
                raise ValueError(f"regions {a.name!r} and {b.name!r} overlap")
        return self

    @property
    def size(self) -> tuple[float, float]:
        """Bounding box (width, height) in m."""
        if self.shape == "rectangle":
            return float(self.width), float(self.height)
        return float(self.diameter), float(self.diameter)


class MaterialConfig(FrozenModel):
    """Micro-parameters of the linear parallel bond rock (Potyondy & Cundall 2004; PFC
    ``linearpbond`` with the deformability method for both parts) and the platens.

    Defaults are P&C (2004)'s PFC2D Lac du Bonnet granite set (E_c = pb_emod = 62 GPa,
    kappa = 2.5, mu = 0.5, sigma_c = tau_c = 157 MPa, lambda = 1), listed with sources in
    docs/specimen.md.
    """

    emod: Stress = Field(default=62e9, gt=0)
    kratio: float = Field(default=2.5, gt=0)
    fric: float = Field(default=0.5, ge=0)
    pb_emod: Stress = Field(default=62e9, gt=0)
    pb_kratio: float = Field(default=2.5, gt=0)
    pb_ten: Stress = Field(default=157e6, gt=0)
    pb_coh: Stress = Field(default=157e6, gt=0)
    # Bond friction angle (deg in configs, radians here); PFC's default is 0.
    pb_fa: Angle = Field(default=0.0, ge=0.0, lt=math.pi / 2)
    pb_mcf: float = Field(default=1.0, ge=0.0, le=1.0)
    pb_rmul: float = Field(default=1.0, gt=0)
    # Platens: deformability method with L = r, so the default (the rock's emod) makes a disc
    # against a platen as stiff as against its mirror image; frictionless, as in UCS tests
    # (the soft gypsum joint study: "zero friction ... between the particle assembly and walls").
    platen_emod: Stress | None = Field(default=None, gt=0)
    platen_fric: float = Field(default=0.0, ge=0)

    def rock_law(self) -> ParallelBondLaw:
        """The rock's contact law: the linear parallel bond of these micro-parameters."""
        return ParallelBondLaw(
            emod=self.emod,
            kratio=self.kratio,
            fric=self.fric,
            pb_emod=self.pb_emod,
            pb_kratio=self.pb_kratio,
            pb_ten=self.pb_ten,
            pb_coh=self.pb_coh,
            pb_fa=self.pb_fa,
            pb_mcf=self.pb_mcf,
            pb_rmul=self.pb_rmul,
        )

    def platen_law(self) -> LinearLaw:
        """The platens' (and walls') contact law."""
        e = self.emod if self.platen_emod is None else self.platen_emod
        return LinearLaw(emod=e, kratio=self.kratio, fric=self.platen_fric)
