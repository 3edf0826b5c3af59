"""The lab runs the validation cases measure, each built at one of two sizes.

``quick``: the fast tier's 20 x 12 mm box (~220 discs), 1.2 mm of shear. ``full``: the 30 x 20
mm box (~560 discs) of the lab-scale tests, 3 mm of shear (planar) or 1.5 mm (saw-tooth). Both
use discs of 0.4-0.66 mm and one seed, so a case's number is reproducible bit for bit.

The rock is made strong (bonds of 200 MPa, E = 5 GPa) in the joint cases: they check the joint,
and no bond should break at 7 MPa of normal stress. Joint stiffnesses span the studies' range:
the soft mortar joint of the improved shear box genesis study (Table 1: kn 11.6, ks 4.5 GPa/m)
and the stiff sandstone joint of the CNS roughness study (kn 480, ks 55 GPa/m).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from pathlib import Path

from jointlab.config import load_config
from jointlab.lab.closure.run import ClosureConfig
from jointlab.lab.shear.config import ShearConfig

BOX = {
    "quick": {"width": "20 mm", "height": "12 mm"},
    "full": {"width": "30 mm", "height": "20 mm"},
}
PLANAR_SHEAR = {"quick": 1.2e-3, "full": 3e-3}
SAWTOOTH_SHEAR = {"quick": 1.0e-3, "full": 1.5e-3}

SPECIMEN = {
    "r_min": "0.4 mm",
    "r_max": "0.66 mm",
    "porosity": 0.165,
    "porosity_tolerance": 0.02,
    "isotropic_stress": "0.1 MPa",
    "seed": 3,
}
STRONG_ROCK = {
    "emod": "5 GPa",
    "pb_emod": "5 GPa",
    "pb_ten": "200 MPa",
    "pb_coh": "200 MPa",
    "pb_fa": 30,
}
JOINTS = {
    # The improved shear box genesis study, Table 1 (SBG mortar joint).
    "soft": {"sj_kn": "11.6 GPa/m", "sj_ks": "4.5 GPa/m"},
    # The CNS roughness study's sandstone joint.
    "stiff": {"sj_kn": "480 GPa/m", "sj_ks": "55 GPa/m"},
}

DEMO = Path(__file__).resolve().parents[1] / "data" / "demo_shear.toml"


@dataclass(frozen=True)
class LabRun:
    """One run: its name (its folder under runs/), the test and its config."""

    name: str
    test: str  # "shear" or "closure"
    config: ShearConfig | ClosureConfig


def shear_config(size: str, *, joint: dict, normal: dict, displacement: float) -> ShearConfig:
    data = {
        "threads": 1,
        "specimen": {**SPECIMEN, **BOX[size]},
        "material": copy.deepcopy(STRONG_ROCK),
        "joint": joint,
        "box": {"moving": "upper"},
        "normal": normal,
        # The shear test's own rate (its default inertial number, 5e-5): at twice it the stiff
        # joint (480 / 55 GPa/m) peaked 5.8% above mu sigma_n, at it 2.9%, at half of it 1.5%
        # (the quick cut box), the block's inertia in the peak.
        "shearing": {
            "displacement": displacement,
            "sample_every": 200,
            "circles": 0,
        },
    }
    return ShearConfig.model_validate(data)


def planar(size: str, stiffness: str, mu: float, stress: float, method: str) -> LabRun:
    name = f"planar_{stiffness}_mu{mu:g}_{stress / 1e6:g}MPa_{method}"
    cfg = shear_config(
        size,
        joint={"method": method, "law": {**JOINTS[stiffness], "sj_fric": mu}},
        normal={"stress": stress},
        displacement=PLANAR_SHEAR[size],
    )
    return LabRun(name, "shear", cfg)


def _normal(stress: float, k_cns: float | None) -> tuple[dict, str]:
    """The [normal] section (CNL, or CNS with k_cns) and its name in the run's."""
    if k_cns is None:
        return {"stress": stress}, "cnl"
    return {"stress": stress, "k_cns": k_cns}, "cns"


def sawtooth(size: str, angle: float, *, k_cns: float | None = None) -> LabRun:
    """A saw-tooth of ``angle`` deg and 10 mm base at 0.3 MPa, soft joint, mu 0.7, cut."""
    normal, mode = _normal(0.3e6, k_cns)
    cfg = shear_config(
        size,
        joint={
            "method": "cut",
            "law": {**JOINTS["soft"], "sj_fric": 0.7},
            "profile": {"kind": "sawtooth", "angle": angle, "base": "10 mm"},
        },
        normal=normal,
        displacement=SAWTOOTH_SHEAR[size],
    )
    return LabRun(f"sawtooth{angle:g}_{mode}", "shear", cfg)


def dilating(size: str, psi: float, *, k_cns: float | None = None) -> LabRun:
    """A planar soft joint of dilation angle ``psi`` deg at 1 MPa, mu 0.7, cut."""
    normal, mode = _normal(1e6, k_cns)
    cfg = shear_config(
        size,
        joint={"method": "cut", "law": {**JOINTS["soft"], "sj_fric": 0.7, "sj_da": psi}},
        normal=normal,
        displacement=PLANAR_SHEAR[size],
    )
    return LabRun(f"dilation{psi:g}_{mode}", "shear", cfg)


def gypsum(stress: float) -> LabRun:
    """The demo: the soft gypsum joint (JRC 16.8) at ``stress``, as the demo runs it."""
    cfg = load_config(DEMO, ShearConfig)
    # Validated again from JSON mode, which keeps the angles' unit (a plain dump would not).
    data = cfg.model_dump(mode="json")
    data["normal"]["stress"] = stress
    cfg = ShearConfig.model_validate(data)
    return LabRun(f"gypsum_{stress / 1e6:g}MPa", "shear", cfg)


def closure(size: str) -> LabRun:
    """A cut planar Barton-Bandis joint (the improved shear box genesis study's Table 4:
    k_ini 6 GPa/m, V_m 0.397 mm) loaded twice to 5 MPa between platens, with PFC's sections (the
    default; examples/closure_quick.toml is the same test with the sections normalised)."""
    data = {
        "threads": 1,
        "specimen": {**SPECIMEN, **BOX[size]},
        "material": {"emod": "1 GPa", "pb_emod": "1 GPa", "pb_ten": "20 MPa", "pb_coh": "20 MPa"},
        "joint": {
            "method": "cut",
            "law": {
                "sj_bb_kini": "6 GPa/m",
                "sj_bb_vm": "0.397 mm",
                "sj_bb_kwall": "100 GPa/m",
                "sj_bb_dmax": "0.3 mm",
                "sj_ks": 0.0,
                "sj_fric": 0.7,
            },
        },
        "loading": {"target_stress": "5 MPa", "cycles": 2, "velocity": "20 mm/s"},
    }
    return LabRun("closure", "closure", ClosureConfig.model_validate(data))
