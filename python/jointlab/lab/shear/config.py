"""Config of a direct shear test: specimen, joint, box, normal condition, shearing.

Every physical field takes SI floats or unit strings ("1 MPa", "0.5 mm", "1 GPa/m"); unknown
keys are errors. The TOML file maps one to one onto :class:`ShearConfig`; examples/ holds
the papers' set-ups.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import Field, model_validator

from jointlab.config import StrictModel
from jointlab.lab.specimen_test import SpecimenTest
from jointlab.specimen.config import MaterialConfig
from jointlab.specimen.joint_config import JointConfig
from jointlab.units import Angle, Length, StiffnessPerArea, Stress, Velocity

# The shear zone of a sliding joint is taken as ten mean particle diameters thick, the usual
# width of a granular shear band (GDR MiDi 2004): gamma_dot = v / (10 d) in I = gamma_dot d
# sqrt(rho / P), so I = v sqrt(rho / P) / 10 whatever the particle size.
SHEAR_BAND_DIAMETERS = 10.0
# Above this the run is refused unless forced; above 1e-3 it is warned about.
REFUSED_INERTIAL_NUMBER = 1e-2
# The largest shear displacement, as a fraction of the specimen width. The box's two halves
# (lab/shear/box.py) start face to face over the whole width W and slide apart: after a
# displacement u they overlap over W - u only, while the normal stress (the top servo's force
# over W) and the shear stress (the reaction over the joint length) stay nominal, per the full
# joint; each half's leading end then overhangs the other by u with no wall beneath it. Past
# u = W / 2 the joint in contact is less than half the one the stresses are divided by.
MAX_SHEAR_FRACTION = 0.5


class BoxConfig(StrictModel):
    """Which half moves (the soft gypsum joint study moved the lower part, the improved shear box
    genesis study the upper one) and whether the upper block may tilt (the top platen as two
    independently servo-controlled halves)."""

    moving: Literal["upper", "lower"] = "lower"
    upper_rotation: bool = False
    # Opening between the two halves' lateral walls at the joint; default: the largest
    # particle diameter (lab boxes leave a gap of a few grain sizes so the halves never touch).
    gap: Length | None = Field(default=None, ge=0)


class NormalConfig(StrictModel):
    """The normal boundary condition: CNL at ``stress``, or CNS (``k_cns`` given) with
    sigma_n = stress + k_cns delta_n (eq. 16 of the CNS roughness study)."""

    stress: Stress = Field(gt=0, description="sigma_n0, compression positive")
    k_cns: StiffnessPerArea | None = Field(default=None, ge=0)
    # Servo gain alpha (docs/engine.md, "Walls and servos"); 0.5 halves the error per step on a
    # stiff block.
    servo_gain: float = Field(default=0.5, gt=0, lt=1)
    # Integral gain beta of the shearing servo (docs/engine.md, "Walls and servos"): it removes
    # the standing error a proportional servo needs to follow a dilating joint (measured on the
    # validation suite's quick 20 deg saw-tooth under CNL: 2.6% of sigma_n with 0, 0.47% with
    # 1e-3, 0.18% with 1e-2); 0 is PFC's proportional servo.
    servo_integral_gain: float = Field(default=1e-2, ge=0, lt=1)
    # Consolidation ends when the normal stress is within this fraction of its target and the
    # specimen is in equilibrium (mean unbalanced force / mean contact force below
    # consolidation_ratio).
    consolidation_tolerance: float = Field(default=0.01, gt=0, lt=0.5)
    consolidation_ratio: float = Field(default=1e-3, gt=0, lt=0.1)
    max_consolidation_steps: int = Field(default=400_000, ge=1000)


class ShearingConfig(StrictModel):
    """How far and how fast to shear, and what to record.

    The default velocity gives the inertial number ``inertial_number`` at the test's normal
    stress (I = v sqrt(rho / sigma_n) / 10, see SHEAR_BAND_DIAMETERS); the run is warned about
    above 1e-3 and refused above 1e-2 unless ``force``.
    """

    displacement: Length = Field(gt=0, description="shear displacement at which to stop")
    velocity: Velocity | None = Field(default=None, gt=0)
    # Measured on a 30 mm planar joint of ~560 discs: at I = 2e-4 the box reaction swings by
    # +-6% about mu sigma_n and the servo by 2%; at 5e-5 by +-1.5% and 1.5%.
    inertial_number: float = Field(default=5e-5, gt=0, lt=1e-2)
    force: bool = False
    sample_every: int = Field(default=200, ge=1, description="steps between samples")
    # Snapshots (VTK) at these shear displacements, plus the peak and the end.
    snapshots_at: list[Length] = Field(default_factory=list)
    # Measurement circles centred on the joint, evenly along it (the soft gypsum joint study used
    # six).
    circles: int = Field(default=6, ge=0, le=64)
    circle_radius: Length | None = Field(default=None, gt=0)
    checkpoint_seconds: float = Field(default=300.0, gt=0)
    max_steps: int = Field(default=50_000_000, ge=1)


class TheoryConfig(StrictModel):
    """What the comparison with Barton (JRC-JCS) and Patton needs. ``jrc`` defaults to the
    profile's for a PHV profile, ``phi_b`` to atan(sj_fric) (the basic friction a planar joint
    of this smooth joint shows), Patton's ``asperity_angle`` to a saw-tooth's angle."""

    jrc: float | None = Field(default=None, ge=0, le=20)
    jcs: Stress | None = Field(default=None, gt=0)
    phi_b: Angle | None = Field(default=None, ge=0, lt=math.pi / 2)
    asperity_angle: Angle | None = Field(default=None, ge=0, lt=math.pi / 2)


class ShearConfig(SpecimenTest):
    """A direct shear test of a jointed specimen."""

    # A shear config may leave the rock out (MaterialConfig's defaults); the other tests must
    # name theirs.
    material: MaterialConfig = Field(default_factory=MaterialConfig)
    joint: JointConfig
    box: BoxConfig = Field(default_factory=BoxConfig)
    normal: NormalConfig
    shearing: ShearingConfig
    theory: TheoryConfig = Field(default_factory=TheoryConfig)

    @model_validator(mode="after")
    def _checks(self) -> ShearConfig:
        if self.specimen.shape != "rectangle":
            raise ValueError("specimen.shape: a shear box holds a rectangular specimen")
        limit = MAX_SHEAR_FRACTION * self.specimen.width
        if self.shearing.displacement > limit:
            raise ValueError(
                f"shearing.displacement = {self.shearing.displacement * 1e3:.4g} mm is more than "
                f"the box allows: at most {MAX_SHEAR_FRACTION:g} of the specimen width "
                f"{self.specimen.width * 1e3:.4g} mm, {limit * 1e3:.4g} mm (beyond it the halves "
                "overlap over less than half the joint; docs/shear.md)"
            )
        outside = [d for d in self.shearing.snapshots_at if not 0 < d < self.shearing.displacement]
        if outside:
            raise ValueError(
                f"shearing.snapshots_at: {outside[0] * 1e3:.4g} mm is not between 0 and "
                f"shearing.displacement ({self.shearing.displacement * 1e3:.4g} mm); the peak "
                "and the end get their snapshots anyway"
            )
        r, w, h = self.shearing.circle_radius, self.specimen.width, self.specimen.height
        if r is not None and self.shearing.circles and 2 * r > min(w, h):
            raise ValueError(
                f"shearing.circle_radius = {r * 1e3:.4g} mm: a measurement circle must fit in "
                f"the {w * 1e3:.4g} x {h * 1e3:.4g} mm specimen (radius at most "
                f"{min(w, h) * 500:.4g} mm)"
            )
        i = self.inertial_number()
        if i > REFUSED_INERTIAL_NUMBER and not self.shearing.force:
            raise ValueError(
                f"shearing.velocity = {self.velocity():.4g} m/s gives an inertial number of "
                f"{i:.2e} at {self.normal.stress / 1e6:.4g} MPa, above "
                f"{REFUSED_INERTIAL_NUMBER:g}: the test would be dynamic, not quasi-static "
                "(lower the velocity, or set shearing.force = true to run it anyway)"
            )
        return self

    def velocity(self) -> float:
        """The shear velocity (m/s): the configured one, or the one giving the target
        inertial number at the initial normal stress."""
        if self.shearing.velocity is not None:
            return float(self.shearing.velocity)
        rho = self.specimen.density
        return (
            SHEAR_BAND_DIAMETERS
            * self.shearing.inertial_number
            * math.sqrt(self.normal.stress / rho)
        )

    def inertial_number(self) -> float:
        """I of the shear velocity at the initial normal stress."""
        return (
            self.velocity()
            * math.sqrt(self.specimen.density / self.normal.stress)
            / (SHEAR_BAND_DIAMETERS)
        )

    def circle_radius(self) -> float:
        """Measurement circle radius (m): the configured one, or one that fits the circles
        side by side along the joint and inside an eighth of the specimen height. The shear
        stress on horizontal planes falls off away from the joint (the box pushes each block
        from its side), so a circle reads less than the joint carries, by about
        4 R / (3 pi h) for a half-height h: 10% at R = h / 4."""
        if self.shearing.circle_radius is not None:
            return float(self.shearing.circle_radius)
        n = max(self.shearing.circles, 1)
        return min(0.5 * self.specimen.width / n, 0.125 * self.specimen.height)
